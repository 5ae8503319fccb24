"""Single-env step throughput of RemusTracking-RT1-v0 against Gymnasium's Pendulum-v1, in one run.

    python benchmarks/env_step.py [--steps 20000] [--repeats 5]

Both envs are made with ``gym.make`` (the usual wrappers included), stepped with a fixed random
action, reset when an episode ends; repeats alternate between the two and the median is reported.
Target: RemusTracking >= 0.5x Pendulum with the default integrator.
"""

import argparse
import platform
import statistics
import time

import gymnasium as gym
import numpy as np

import envs  # noqa: F401


def steps_per_second(env, n_steps: int) -> float:
    env.reset(seed=0)
    action = env.action_space.sample()
    start = time.perf_counter()
    for _ in range(n_steps):
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    return n_steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    configs = {
        "Pendulum-v1": {},
        "RemusTracking-RT1-v0 (rk4 x2, default)": {},
        "RemusTracking-RT1-v0 (euler x10)": {"integrator": "euler", "substeps": 10},
    }
    made = {name: gym.make(name.split(" ")[0], **kw) for name, kw in configs.items()}
    results = {name: [] for name in configs}
    for _ in range(args.repeats):
        for name, env in made.items():
            results[name].append(steps_per_second(env, args.steps))
    base = statistics.median(results["Pendulum-v1"])
    print(
        f"# env_step: {platform.processor() or platform.machine()}, python {platform.python_version()}, "
        f"numpy {np.__version__}, {args.repeats} alternating repeats x {args.steps} steps"
    )
    print(f"{'env':45s} {'steps/s (median)':>16s} {'ratio to Pendulum':>18s}")
    for name, values in results.items():
        med = statistics.median(values)
        print(f"{name:45s} {med:16,.0f} {med / base:18.2f}")


if __name__ == "__main__":
    main()
