"""Does training slow down over a long run? Steps/s over the first and the last 10% of a run.

    python benchmarks/long_run_throughput.py [--steps 100000] [--no-flush] [--n 2] [--csv out.csv]

MPQDPG (paper defaults, n = m = ``--n``) on RemusTracking-RT1-v0, one torch thread. With the
critics' L2 weight decay, weights drift into the denormal float range, which is very slow on x86
CPUs; MPQDPG flushes denormals while it learns (``flush_denormals=True``, the default).
``--no-flush`` turns that off, to see the slowdown it prevents. Prints steps/s per window of
``--window`` steps, the first and last 10%, their ratio and the fraction of denormal critic weights.
"""

from __future__ import annotations

import argparse
import csv
import time

import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from tqdm import tqdm

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg import MPQDPG


class Timer(BaseCallback):
    def __init__(self, window: int, total: int):
        super().__init__()
        self.window = window
        self.rows: list[tuple[int, float]] = []
        self.last = time.perf_counter()
        self.bar = tqdm(total=total, unit="step")

    def _on_step(self) -> bool:
        if self.num_timesteps % self.window == 0:
            now = time.perf_counter()
            self.rows.append((self.num_timesteps, self.window / (now - self.last)))
            self.last = now
            self.bar.update(self.window)
            self.bar.set_postfix(steps_per_s=f"{self.rows[-1][1]:.0f}")
        return True


def denormal_fraction(model: MPQDPG) -> float:
    tiny = th.finfo(th.float32).tiny
    weights = th.cat([p.detach().flatten() for p in model.critic.parameters()])
    return float(((weights != 0) & (weights.abs() < tiny)).float().mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--window", type=int, default=1000)
    parser.add_argument("--n", type=int, default=2, help="n = m")
    parser.add_argument("--no-flush", action="store_true", help="do not flush denormals (to show the slowdown)")
    parser.add_argument("--csv", default=None, help="write the per-window steps/s here")
    args = parser.parse_args()
    th.set_num_threads(1)
    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", n_actors=args.n, n_critics=args.n, seed=0, device="cpu",
                   flush_denormals=not args.no_flush)  # fmt: skip
    timer = Timer(args.window, args.steps)
    model.learn(args.steps, callback=timer)
    timer.bar.close()
    rows = timer.rows[1:]  # the first window holds set-up and learning_starts
    tenth = max(1, len(rows) // 10)
    first = sum(r for _, r in rows[:tenth]) / tenth
    last = sum(r for _, r in rows[-tenth:]) / tenth
    mode = "denormals flushed" if not args.no_flush else "denormals NOT flushed"
    print(f"# long_run_throughput: MPQDPG n=m={args.n}, {args.steps} steps, {mode}")
    print(f"first 10%: {first:.1f} steps/s   last 10%: {last:.1f} steps/s   last/first: {last / first:.2f}")
    print(f"denormal critic weights at the end: {100 * denormal_fraction(model):.3f}%")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["timesteps", "steps_per_s"])
            writer.writerows(timer.rows)


if __name__ == "__main__":
    main()
