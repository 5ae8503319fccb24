"""The tracking goal: each run's deterministic evaluations against the classical controllers on the same starts.

A run of a spec with ``eval_seed: 0`` and ``eval_episodes: 20`` is evaluated on ``reset(seed=0..19)``, the
20 random starts of the controllers' table (``python -m sb3_mpqdpg.evaluate los-pid nmpc --episodes 20
--seed 0``, kept in ``docs/results/controllers_<RT>/summary.csv``). The goal holds for a run when the
**median** of its evaluations over a window of episodes (default 100-150) is better than LOS-PID's mean:
held over 6 evaluations, not one lucky one. ``python -m sb3_mpqdpg.experiments goal SPEC`` prints the table
(one row per run, every seed) and draws the evaluation curves against the controllers' means.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sb3_mpqdpg.experiments.tables import read_run_eval
from sb3_mpqdpg.experiments.folders import LIVE_EVAL_FILE
from sb3_mpqdpg.experiments.spec import REPO_ROOT, Spec, repo_relative

CONTROLLERS_FOLDER = REPO_ROOT / "docs" / "results"
GOAL_WINDOW = (100, 150)


def controller_means(trajectory: str, folder: str | Path = CONTROLLERS_FOLDER) -> dict[str, float]:
    """Each classical controller's mean total reward (eq. 15) over the starts of ``controllers_<RT>/summary.csv``."""
    path = Path(folder) / f"controllers_{trajectory}" / "summary.csv"
    if not path.exists():
        raise ValueError(
            f"no controllers' table {path} (python -m sb3_mpqdpg.evaluate los-pid nmpc --episodes 20 --seed 0 --out ...)"
        )
    totals: dict[str, list[float]] = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            totals.setdefault(row["controller"], []).append(float(row["total_reward"]))
    return {name: float(np.mean(values)) for name, values in totals.items()}


@dataclass
class GoalRow:
    run: str
    trajectory: str
    episodes: int  # evaluated so far
    median: float | None  # of the evaluations inside the window; None before the window
    in_window: int
    best: float
    best_episode: int
    last: float
    los_pid: float | None  # None: no controllers' table on the run's references (random references of its own)
    nmpc: float | None

    @property
    def ratio(self) -> float | None:
        """The window's median cost over LOS-PID's mean cost (below 1: better than LOS-PID)."""
        return None if self.median is None or self.los_pid is None else self.median / self.los_pid

    @property
    def met(self) -> bool:
        return self.median is not None and self.los_pid is not None and self.median > self.los_pid

    @property
    def beats_nmpc(self) -> bool:
        return self.median is not None and self.nmpc is not None and self.median > self.nmpc


def goal_rows(spec: Spec, out: Path, window: tuple[int, int] = GOAL_WINDOW,
              controllers: str | Path = CONTROLLERS_FOLDER) -> list[GoalRow]:  # fmt: skip
    """One :class:`GoalRow` per run of ``spec`` with at least one evaluation, one more, named
    ``<run> (live actors)``, for a run with ``actor_averaging`` that evaluated its live actors too, and one
    named ``<run> on <trajectory>`` for each of its ``eval_trajectories`` (against that trajectory's controllers).
    The controllers' table of the random references is of the env's default ones: a run that draws others
    (``random_min_radius``, ``random_radius_law``, ...) has no controllers' means on its own trajectory (None)."""
    means = {t: controller_means(t, controllers) for t in _trajectories(spec)}
    rows = []
    for cfg in spec.runs():
        random = "Random" in (cfg.trajectory, *cfg.eval_trajectories)
        own_means = means if not random or _default_references(cfg) else {**means, "Random": {}}
        curves = [
            (cfg.name, cfg.trajectory, read_run_eval(cfg, Path(out))),
            (f"{cfg.name} (live actors)", cfg.trajectory, read_run_eval(cfg, Path(out), name=LIVE_EVAL_FILE)),
        ]  # none without averaging
        curves += [(f"{cfg.name} on {t}", t, read_run_eval(cfg, Path(out), name=f"eval_{t}.csv"))
                   for t in cfg.eval_trajectories]  # fmt: skip
        for name, trajectory, (episodes, rewards) in curves:
            if len(episodes) == 0:
                continue
            inside = (episodes >= window[0]) & (episodes <= window[1])
            best = int(np.argmax(rewards))
            rows.append(GoalRow(name, trajectory, int(episodes[-1]),
                                float(np.median(rewards[inside])) if inside.any() else None, int(inside.sum()),
                                float(rewards[best]), int(episodes[best]), float(rewards[-1]),
                                own_means[trajectory].get("los-pid"), own_means[trajectory].get("nmpc")))  # fmt: skip
    return rows


def _default_references(cfg) -> bool:
    """Whether the run's random references (if it draws any) are the env's default ones, those of
    ``controllers_Random/summary.csv``."""
    from envs.remus_tracking import random_reference_options
    from sb3_mpqdpg.experiments.training import run_env_kwargs

    return random_reference_options(run_env_kwargs(cfg)) == random_reference_options({})


def _trajectories(spec: Spec) -> list[str]:
    """Every trajectory a run of the spec trains or is evaluated on (a variant may add its own), in order."""
    return list(dict.fromkeys(t for cfg in spec.runs() for t in (cfg.trajectory, *cfg.eval_trajectories)))


def _number(x: float | None, digits: int = 1) -> str:
    return "-" if x is None else f"{x:,.{digits}f}".replace(",", " ")


def goal_table(rows: list[GoalRow], window: tuple[int, int] = GOAL_WINDOW) -> str:
    lo, hi = window
    lines = [f"| run | evaluated to | median {lo}-{hi} (n) | x LOS-PID | goal | beats NMPC | best (episode) | last |",
             "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows:
        goal = "-" if r.ratio is None else ("yes" if r.met else "no")
        nmpc = "-" if r.median is None or r.nmpc is None else ("yes" if r.beats_nmpc else "no")
        lines.append(f"| {r.run} | {r.episodes} | {_number(r.median)} ({r.in_window}) | {_number(r.ratio, 2)} | {goal} | "
                     f"{nmpc} | {_number(r.best)} ({r.best_episode}) | {_number(r.last)} |")  # fmt: skip
    return "\n".join(lines)


def goal_figure(spec: Spec, out: Path, path: Path, controllers: str | Path = CONTROLLERS_FOLDER,
                window: tuple[int, int] = GOAL_WINDOW) -> Path:  # fmt: skip
    """Each run's evaluations (cost, log axis) against LOS-PID's and NMPC's means, one panel per trajectory,
    the goal's window shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    trajectories = _trajectories(spec)
    runs = list(spec.runs())
    entries = 3 + max(
        sum(t in (c.trajectory, *c.eval_trajectories) for c in runs) for t in trajectories
    )  # + controllers, window
    legend_height = 0.16 * -(-entries // 2)  # inches: two columns of legend under each panel
    height = 4.2 + legend_height
    fig, axes = plt.subplots(1, len(trajectories), figsize=(6.5 * len(trajectories), height), squeeze=False)
    variants = list(spec.variants)
    styles = ["-", "--", ":", "-."]
    for ax, trajectory in zip(axes[0], trajectories, strict=True):
        for cfg in (c for c in spec.runs() if trajectory in (c.trajectory, *c.eval_trajectories)):
            own = cfg.trajectory == trajectory
            episodes, rewards = read_run_eval(cfg, Path(out), name="eval.csv" if own else f"eval_{trajectory}.csv")
            if len(episodes):
                i = variants.index(cfg.variant)
                ax.plot(episodes, -rewards, color=f"C{i % 10}", ls=styles[cfg.seed % len(styles)], lw=1.2,
                        label=f"{cfg.variant}{'' if own else f' ({cfg.trajectory})'} seed {cfg.seed}")  # fmt: skip
        for name, color in (("los-pid", "k"), ("nmpc", "0.5")):
            mean = controller_means(trajectory, controllers).get(name)
            if mean is not None:
                which = " (the default random references)" if trajectory == "Random" else ""
                ax.axhline(-mean, color=color, lw=1.5, ls="--", label=f"{name} mean {mean:.1f}{which}")
        ax.axvspan(*window, color="0.9", zorder=0, label=f"goal window {window[0]}-{window[1]}")
        ax.set_yscale("log")
        ax.set_xlabel("training episodes")
        ax.set_ylabel("cost (-total reward), mean of the 20 starts")
        ax.set_title(f"{trajectory}: deterministic policy on reset(seed=0..19)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, frameon=False)  # under it
    fig.subplots_adjust(left=0.05, right=0.98, wspace=0.25, top=1 - 0.4 / height, bottom=(legend_height + 0.7) / height)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def goal_report(spec: Spec, out: Path, figures_folder: Path | None = None, window: tuple[int, int] = GOAL_WINDOW,
                controllers: str | Path = CONTROLLERS_FOLDER) -> str:  # fmt: skip
    """The goal table in markdown, with the controllers' means and (with ``figures_folder``) the figure."""
    if spec.eval_seed != 0 or spec.eval_episodes != 20:
        raise ValueError(f"spec {spec.name!r}: the goal compares with the controllers' 20 starts; it needs eval_seed: 0 "
                         f"and eval_episodes: 20 (has {spec.eval_seed!r} and {spec.eval_episodes})")  # fmt: skip
    shown = spec.name if spec.path is None else repo_relative(spec.path)  # as a command run from the repository names it
    lines = [f"# {spec.name}: the deterministic policy on the controllers' 20 starts against LOS-PID and NMPC", "",
             f"`python -m sb3_mpqdpg.experiments goal {shown}`: each run's "
             f"evaluations (mean total reward, eq. (15), over reset(seed=0..19)); the goal holds when the median of "
             f"those in episodes {window[0]}-{window[1]} beats LOS-PID's mean. x LOS-PID is that median's cost over "
             f"LOS-PID's (below 1: better).", ""]  # fmt: skip
    for trajectory in _trajectories(spec):
        means = controller_means(trajectory, controllers)
        lines.append(f"{trajectory}: " + ", ".join(f"{name} {mean:.1f}" for name, mean in sorted(means.items())))
    lines += ["", goal_table(goal_rows(spec, out, window, controllers), window)]
    if figures_folder is not None:
        path = goal_figure(spec, out, Path(figures_folder) / "goal.png", controllers, window).resolve()
        docs = REPO_ROOT / "docs"  # a report under docs/results/ links its figure from there
        link = os.path.relpath(path, docs / "results") if path.is_relative_to(docs) else path.as_posix()
        lines += ["", f"![evaluations against the controllers]({link})"]
    return "\n".join(lines) + "\n"
