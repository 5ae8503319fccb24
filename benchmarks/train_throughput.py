"""Training throughput: env steps per second with one gradient update per step, MPQDPG against SB3.

    python benchmarks/train_throughput.py [--steps 1500] [--repeats 3] [--threads 1] [--device cpu]

RemusTracking-RT1-v0, 400-300 networks, batch 64, buffer 10 000, one update per env step, for
MPQDPG with n = m = 2, 4, 6 and SB3's DDPG and TD3 with the same networks. All models are built
first and warmed up past ``learning_starts``; then the repeats alternate between the models
(``learn(steps)`` each), with the same torch thread count and denormals flushed for every side.
The median of the repeats is reported with its ratio to DDPG. The targets on CPU:
n = m = 2 >= 1.0x DDPG, n = m = 4 >= 0.75x, n = m = 6 >= 0.6x.

SB3's DDPG and TD3 use plain Adam; MPQDPG uses the fused Adam kernel by default. The row
"DDPG (fused Adam)" shows SB3's DDPG with the same kernel, so both readings are on the table.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np
import torch as th
from stable_baselines3 import DDPG, TD3
from stable_baselines3.common.noise import OrnsteinUhlenbeckActionNoise

import sb3_mpqdpg  # noqa: F401  (registers the env)
from sb3_mpqdpg import MPQDPG

ENV_ID = "RemusTracking-RT1-v0"
TARGETS = {"MPQDPG n=m=2": 1.0, "MPQDPG n=m=4": 0.75, "MPQDPG n=m=6": 0.6}


def build(name: str, device: str):
    common = dict(buffer_size=10_000, batch_size=64, learning_starts=64, train_freq=1, gradient_steps=1,
                  seed=0, device=device)  # fmt: skip
    noise = OrnsteinUhlenbeckActionNoise(np.zeros(2), 0.32 * np.ones(2), theta=0.15, dt=1.0)
    if name.startswith("MPQDPG"):
        n = int(name[-1])
        return MPQDPG("MlpPolicy", ENV_ID, n_actors=n, n_critics=n, **common)
    net = dict(net_arch=[400, 300])
    if name == "DDPG (fused Adam)":
        net["optimizer_kwargs"] = {"fused": True}
    cls = DDPG if name.startswith("DDPG") else TD3
    return cls("MlpPolicy", ENV_ID, action_noise=noise, policy_kwargs=net, **common)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=1500, help="env steps per timed repeat")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=1, help="torch intra-op threads, the same for every model")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--warmup", type=int, default=300)
    args = parser.parse_args()

    th.set_num_threads(args.threads)
    th.set_flush_denormal(True)  # for every model alike (MPQDPG does it itself inside learn)
    names = ["DDPG", "DDPG (fused Adam)", "TD3", "MPQDPG n=m=2", "MPQDPG n=m=4", "MPQDPG n=m=6"]
    models = {name: build(name, args.device) for name in names}
    for model in models.values():
        model.learn(args.warmup)
    results: dict[str, list[float]] = {name: [] for name in names}
    for _ in range(args.repeats):
        for name, model in models.items():
            start = time.perf_counter()
            model.learn(args.steps, reset_num_timesteps=False)
            results[name].append(args.steps / (time.perf_counter() - start))

    device = th.cuda.get_device_name() if args.device.startswith("cuda") else (platform.processor() or platform.machine())
    print(f"# train_throughput: {ENV_ID}, 400-300 nets, batch 64, 1 update/step, device {args.device} ({device}), "
          f"torch {th.__version__}, {args.threads} thread(s), {args.repeats} alternating repeats x {args.steps} steps")  # fmt: skip
    base = statistics.median(results["DDPG"])
    print(f"| {'algorithm':18s} | {'steps/s (median)':>16s} | {'ratio to DDPG':>13s} | {'target':>6s} |")
    print(f"|{'-' * 20}|{'-' * 18}|{'-' * 15}|{'-' * 8}|")
    for name in names:
        med = statistics.median(results[name])
        target = TARGETS.get(name)
        mark = "" if target is None else (f">= {target}" + (" ok" if med / base >= target else " MISSED"))
        print(f"| {name:18s} | {med:16.1f} | {med / base:13.2f} | {mark:>6s} |")


if __name__ == "__main__":
    main()
