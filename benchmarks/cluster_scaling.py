"""One spec of 8 runs on a Ray cluster of one node and of two (one CPU each), started with Ray's CLI; wall-clock ratio.

    python benchmarks/cluster_scaling.py [--episodes 4] [--steps 500] [--out benchmarks/results/cluster_scaling.txt]

Each cluster is a :class:`sb3_mpqdpg.experiments.local_cluster.LocalCluster` on this machine; the spec (DDPG as
the paper sets it, 8 seeds, ``--episodes`` x ``--steps`` each) runs with ``python -m sb3_mpqdpg.experiments run
SPEC --address ...`` into a fresh folder, and the wall time of the whole command is measured. With two nodes the
8 runs go two at a time, so the ideal ratio is 2; on one machine the two nodes share its cores with whatever else
runs there.
"""

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sb3_mpqdpg.experiments.local_cluster import LocalCluster

REPO = Path(__file__).resolve().parents[1]
SPEC = """name: scaling
episodes: {episodes}
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
trajectories: [RT1]
checkpoint_every: {episodes}
eval_every: {episodes}
eval_episodes: 1
env_kwargs: {{episode_steps: {steps}}}
variants:
  ddpg: {{algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}}
"""


def sweep(nodes: int, spec: Path, out: Path) -> float:
    env = {"PYTHONPATH": str(REPO)}
    with LocalCluster(nodes=nodes, cpus_per_node=1, env=env) as cluster:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "sb3_mpqdpg.experiments", "run", str(spec), "--out", str(out),
                        "--address", cluster.address], cwd=REPO, env={**os.environ, **env}, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--out", default=None, help="also write the table here")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        spec = Path(folder) / "scaling.yml"
        spec.write_text(SPEC.format(episodes=args.episodes, steps=args.steps))
        one = sweep(1, spec, Path(folder) / "one")
        two = sweep(2, spec, Path(folder) / "two")
    text = "\n".join([
        f"# cluster_scaling: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}; 8 DDPG runs of {args.episodes} x {args.steps} steps",
        f"{'cluster':28s} {'wall s':>8s} {'speed-up':>9s}",
        f"{'1 node x 1 CPU':28s} {one:8.1f} {1.0:8.2f}x",
        f"{'2 nodes x 1 CPU':28s} {two:8.1f} {one / two:8.2f}x",
    ])  # fmt: skip
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")


if __name__ == "__main__":
    main()
