"""The 20-start evaluation, sequential against batched, side by side in one run.

    python benchmarks/batched_evaluation.py [--repeats 3] [--out benchmarks/results/batched_evaluation.txt]

Evaluates, on ``reset(seed=0..19)`` of RemusTracking-RT1-v0, the published 400-300 MPQ-DPG agents: n = m = 4 of
the paper's formulation (``trained_agents/mpqdpg/RemusTracking-RT1-v0_2``) and n = m = 2 of the tracking
formulation, acting with its actors' weight average (``..._1``, on its tracking observation); and LOS-PID;
each through :func:`sb3_mpqdpg.rollout.run_episode` start after start and through
:func:`sb3_mpqdpg.rollout.run_episodes` (the 20 starts side by side, one ``predict`` per step).
Repeats alternate between the two paths; the median wall time is reported, with the largest relative
difference between the two paths' per-start totals. Targets: >= 5x for a learned agent, >= 2x for LOS-PID.
"""

import argparse
import platform
import statistics
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg import MPQDPG
from envs.controllers import LOSPID
from sb3_mpqdpg.evaluate import saved_env_kwargs
from sb3_mpqdpg.rollout import run_episode, run_episodes

STARTS = [(seed, None) for seed in range(20)]
AGENTS = Path(__file__).resolve().parents[1] / "trained_agents" / "mpqdpg"


def timed(fn):
    start = time.perf_counter()
    records = fn()
    return time.perf_counter() - start, records


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", default=None, help="also write the table here")
    args = parser.parse_args()
    th.set_num_threads(1)
    paper = MPQDPG.load(AGENTS / "RemusTracking-RT1-v0_2" / "RemusTracking-RT1-v0.zip", device="cpu")
    tracking = MPQDPG.load(AGENTS / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip", device="cpu")
    assert paper.n_actors == 4 and paper.policy.net_arch == [400, 300] and tracking.actor_averaging is not None
    env = gym.make("RemusTracking-RT1-v0")
    tracking_env = gym.make(
        "RemusTracking-RT1-v0", **saved_env_kwargs(AGENTS / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip")
    )
    cases = {"MPQ-DPG n = 4 (paper)": (paper, env), "MPQ-DPG n = 2 (tracking)": (tracking, tracking_env),
             "LOS-PID": (LOSPID(env), env)}  # fmt: skip
    lines = [
        f"# batched_evaluation: {platform.processor() or platform.machine()}, python {platform.python_version()}, "
        f"torch {th.__version__} (1 thread), 20 starts x 1000 steps, {args.repeats} alternating repeats",
        f"{'controller':26s} {'sequential s':>12s} {'batched s':>10s} {'speed-up':>9s} {'max rel. diff of totals':>24s}",
    ]
    for name, (controller, env) in cases.items():
        sequential, batched, worst = [], [], 0.0
        for _ in range(args.repeats):
            s_time, s_records = timed(lambda: [run_episode(controller, env, seed=s, options=o) for s, o in STARTS])  # noqa: B023
            b_time, b_records = timed(lambda: run_episodes(controller, env, STARTS))  # noqa: B023
            sequential.append(s_time)
            batched.append(b_time)
            worst = max(worst, *(abs(b.total_reward - a.total_reward) / abs(a.total_reward)
                                 for a, b in zip(s_records, b_records, strict=True)))  # fmt: skip
        s_med, b_med = statistics.median(sequential), statistics.median(batched)
        lines.append(f"{name:26s} {s_med:12.2f} {b_med:10.2f} {s_med / b_med:8.1f}x {worst:24.1e}")
    text = "\n".join(lines)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    assert np.isfinite(worst)


if __name__ == "__main__":
    main()
