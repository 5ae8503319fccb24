"""Table I and the report's other tables, from whatever runs of a spec have written episodes.

Definitions (Section V-A): R is, per episode, the total reward averaged over the seeds;
R_best = max R; R_av and STD-DEV_R are the mean and the (population) standard deviation of R over
the last two-thirds of the episodes (the paper's [500, 1500] of 1500: here episodes E/3 + 1 .. E);
IR_n = 1 - R_av(n) / R_av(baseline). A row holds the seeds that have finished all the spec's
episodes; a variant none of whose seeds has finished yet shows its partial seeds, cut to the episodes
they all have (its "episodes" column then reads "540 of 1000 (unfinished)", and it has no IR_n). Partial seeds left out of a
row are listed under "Missing or unfinished" as such, so a seed still running never shortens the
window of the finished ones. Where a row and the baseline's hold different seeds, IR_n is also given
on the seeds they share, in brackets ("-3.36 (-1.20 on seed 0)").

Whether a curve has flattened (ours; the paper shows it only by its figures): the median cost
(-R) of the last fifth of the episodes over the median cost of the fifth before it
(``trend_ratio``), for the training totals R and for the seed-averaged deterministic evaluations.
A ratio between 0.8 and 1.25 (FLAT_BAND) reads as flattened, below 0.8 as still improving, above
1.25 as getting worse; with fewer than 10 values in a fifth (50 episodes, or 50 evaluations) the
curve is "too short" to read.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sb3_mpqdpg.experiments.spec import RunConfig, Spec

#: Table I of the paper: (R_best, R_av, STD-DEV_R, IR_n) per trajectory and algorithm.
PAPER_TABLE_I = {
    "RT1": {"DDPG": (-333.16, -2500.8, 4720.1, None), 2: (-207.29, -416.11, 326.471, 0.83), 3: (-192.53, -362.95, 319.65, 0.86),
            4: (-192.46, -330.26, 96.45, 0.87), 5: (-133.94, -311.14, 68.92, 0.88), 6: (-105.59, -282.52, 83.22, 0.89)},
    "RT2": {"DDPG": (-281.91, -15746.1, 44999.9, None), 2: (-187.93, -601.33, 2795.5, 0.96), 3: (-141.47, -244.21, 166.30, 0.98),
            4: (-137.52, -267.49, 70.09, 0.98), 5: (-117.95, -243.04, 88.51, 0.99), 6: (-101.56, -274.83, 81.25, 0.98)},
}  # fmt: skip


#: trend_ratio values read as "flattened"
FLAT_BAND = (0.8, 1.25)


def trend_ratio(rewards: np.ndarray, fraction: float = 0.2, min_points: int = 10) -> float | None:
    """Median cost of the last ``fraction`` of ``rewards`` over that of the ``fraction`` before it
    (None when a fraction holds fewer than ``min_points`` values: too short to read)."""
    rewards = np.asarray(rewards, dtype=np.float64)
    k = int(len(rewards) * fraction)
    if k < max(1, min_points):
        return None
    last, before = np.median(-rewards[-k:]), np.median(-rewards[-2 * k : -k])
    return float(last / before) if before != 0 else None


def trend_word(ratio: float | None) -> str:
    if ratio is None:
        return "too short"
    if ratio < FLAT_BAND[0]:
        return "still improving"
    return "flattened" if ratio <= FLAT_BAND[1] else "getting worse"


def read_rewards(folder: Path) -> np.ndarray:
    path = folder / "episodes.csv"
    if not path.exists():
        return np.zeros(0)
    with open(path, newline="") as f:
        return np.array([float(r["total_reward"]) for r in csv.DictReader(f)])


def read_eval(folder: Path, name: str = "eval.csv") -> tuple[np.ndarray, np.ndarray]:
    path = folder / name
    if not path.exists():
        return np.zeros(0), np.zeros(0)
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return np.array([int(r["episode"]) for r in rows]), np.array([float(r["eval_reward"]) for r in rows])


def read_run_eval(cfg: RunConfig, out: Path, upto: int | None = None, name: str = "eval.csv") -> tuple[np.ndarray, np.ndarray]:
    """:func:`read_eval` of a run (its ``name``: ``eval.csv``, or ``eval_live.csv``), cut to its spec's episodes
    (``cfg.episodes``): a run carried further by a longer spec is read to the shorter
    spec's end in that spec's report; ``upto`` cuts it shorter (a row's episodes, where the row is cut to its
    shortest seed)."""
    episodes, rewards = read_eval(cfg.folder(out), name)
    keep = episodes <= (cfg.episodes if upto is None else min(cfg.episodes, upto))
    return episodes[keep], rewards[keep]


@dataclass
class Row:
    variant: str
    trajectory: str
    seeds: int
    episodes: int
    R: np.ndarray  # [episodes] seed-averaged total reward
    per_seed: np.ndarray  # [seeds, episodes]
    seed_ids: tuple[int, ...] = ()  # the seeds of per_seed, in order
    complete: bool = True  # its seeds have all their episodes (else: no seed has, the row goes as far as they do)
    target: int = 0  # the episodes its runs are to have (RunConfig.episodes); 0: as many as it has

    @property
    def window(self) -> np.ndarray:
        return self.R[len(self.R) // 3 :]

    @property
    def R_best(self) -> float:
        return float(self.R.max())

    @property
    def R_av(self) -> float:
        return float(self.window.mean())

    @property
    def std(self) -> float:
        return float(self.window.std())

    def on_seeds(self, seeds: set[int]) -> Row:
        """The row recomputed over those of its seeds in ``seeds``."""
        keep = [i for i, k in enumerate(self.seed_ids) if k in seeds]
        per_seed = self.per_seed[keep]
        return Row(self.variant, self.trajectory, len(keep), self.episodes, per_seed.mean(axis=0), per_seed,
                   tuple(self.seed_ids[i] for i in keep), self.complete, self.target)  # fmt: skip


def table_rows(spec: Spec, out: Path) -> tuple[dict[tuple[str, str], Row], list[str]]:
    """Rows per (trajectory, variant) from the runs' CSVs, and what is missing."""
    groups: dict[tuple[str, str], list[RunConfig]] = {}
    for cfg in spec.runs():
        groups.setdefault((cfg.trajectory, cfg.variant), []).append(cfg)
    rows, missing = {}, []
    for key, cfgs in groups.items():
        series = [read_rewards(cfg.folder(out))[: cfg.episodes] for cfg in cfgs]  # a run may have gone on under a longer spec
        complete = [len(s) == cfg.episodes for s, cfg in zip(series, cfgs, strict=True)]
        for s, cfg, full in zip(series, cfgs, complete, strict=True):
            # a run with all the spec's rows is finished here, done.json or not (a longer spec carrying it on
            # deletes it; a crash after the last checkpoint leaves none): as the runs table reads it
            if not full:
                left_out = " (not in the table)" if any(complete) and len(s) else ""
                missing.append(f"{cfg.name}: {len(s)} of {cfg.episodes} episodes{left_out}")
        kept = [
            (s, cfg.seed) for s, cfg, full in zip(series, cfgs, complete, strict=True) if (full if any(complete) else len(s))
        ]
        if not kept:
            continue
        n = min(len(s) for s, _ in kept)
        per_seed = np.stack([s[:n] for s, _ in kept])
        rows[key] = Row(key[1], key[0], len(kept), n, per_seed.mean(axis=0), per_seed, tuple(k for _, k in kept), any(complete),
                        cfgs[0].episodes)  # fmt: skip
    return rows, missing


def eval_curve(spec: Spec, out: Path, row: Row) -> tuple[np.ndarray, np.ndarray]:
    """Evaluation episodes all the seeds of ``row`` (:func:`table_rows`) have reached, up to the row's
    episodes (a row cut to its shortest seed reads each seed's evaluations to there, as its training
    totals), and the seed-averaged evaluation reward there."""
    cfgs = [c for c in spec.runs() if c.trajectory == row.trajectory and c.variant == row.variant and c.seed in row.seed_ids]
    curves = [c for c in (read_run_eval(cfg, out, upto=row.episodes) for cfg in cfgs) if len(c[0])]
    if not curves:
        return np.zeros(0), np.zeros(0)
    n = min(len(c[0]) for c in curves)
    return curves[0][0][:n], np.mean([c[1][:n] for c in curves], axis=0)


def flattening_table(spec: Spec, out: Path) -> str:
    """Per trajectory and variant: has the training curve, and the evaluation curve, flattened?"""
    rows, _ = table_rows(spec, out)
    lines = [f"Flattening (median cost of the last fifth over the fifth before; {FLAT_BAND[0]}-{FLAT_BAND[1]} reads as flat):", "",
             "| trajectory | variant | episodes | training R: ratio | reading | evaluations | eval: ratio | reading |",
             "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for (trajectory, variant), row in rows.items():
        _, evals = eval_curve(spec, out, row)
        r_train, r_eval = trend_ratio(row.R), trend_ratio(evals)
        fmt = lambda r: "-" if r is None else f"{r:.2f}"  # noqa: E731
        lines.append(f"| {trajectory} | {variant} | {row.episodes} | {fmt(r_train)} | {trend_word(r_train)} | {len(evals)} | "
                     f"{fmt(r_eval)} | {trend_word(r_eval)} |")  # fmt: skip
    return "\n".join(lines) + "\n"


def progress_table(spec: Spec, out: Path, blocks: int = 10) -> str:
    """Per trajectory, how each row came down: the median cost (-total reward) of its seed-averaged
    training curve, and of its seed-averaged deterministic evaluations, per block of episodes (the
    longest row's episodes in ``blocks`` blocks: 100 episodes for a 1000-episode spec)."""
    rows, _ = table_rows(spec, out)
    lines: list[str] = []
    for trajectory in spec.trajectories:
        mine = {variant: row for (t, variant), row in rows.items() if t == trajectory}
        if not mine:
            continue
        longest = max(row.episodes for row in mine.values())
        size = max(1, longest // blocks)
        edges = [(lo + 1, min(lo + size, longest)) for lo in range(0, longest, size)]
        title = (f"Median cost per block of {size} episodes, {trajectory} (training: with exploration noise; "
                 "evaluation: the deterministic policy from the fixed starts):")  # fmt: skip
        lines += [title, "",
                  "| variant | curve | " + " | ".join(f"{a}-{b}" if a != b else f"{a}" for a, b in edges) + " |",
                  "|---|---|" + "---|" * len(edges)]  # fmt: skip
        for variant, row in mine.items():
            episodes, evals = eval_curve(spec, out, row)
            for curve, x, y in (("training", np.arange(1, len(row.R) + 1), row.R), ("evaluation", episodes, evals)):
                cells = []
                for a, b in edges:
                    inside = y[(x >= a) & (x <= b)]
                    cells.append(f"{np.median(-inside):.0f}" if len(inside) else "-")
                lines.append(f"| {variant} | {curve} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


#: "came down" in :func:`seeds_table`: the trailing moving median of the training cost, over this
#: many episodes, stays below this cost from that episode on (our measure of when learning took hold)
CAME_DOWN_WINDOW, CAME_DOWN_COST = 50, 1e5


def came_down_at(rewards: np.ndarray, window: int = CAME_DOWN_WINDOW, cost: float = CAME_DOWN_COST) -> int | None:
    """The first episode (1-based) from which the trailing ``window``-episode median of the cost
    (-total reward; shorter windows over the first episodes) stays below ``cost`` to the end; ``None``
    where it is not below at the last episode."""
    costs = -np.asarray(rewards, dtype=np.float64)
    medians = np.array([np.median(costs[max(0, i - window + 1) : i + 1]) for i in range(len(costs))])
    above = np.flatnonzero(medians >= cost)
    if len(above) == 0:
        return 1 if len(costs) else None
    return None if above[-1] == len(costs) - 1 else int(above[-1]) + 2


def seeds_table(spec: Spec, out: Path) -> str:
    """Per row of the table, seed by seed: R_av over the row's window, the seed's best training
    episode, its best deterministic evaluation, from which episode its training cost came down
    (:func:`came_down_at`), and whether its own curves have flattened (:func:`trend_ratio` of its
    training totals and of its evaluations, as :func:`flattening_table` reads the row's seed
    averages, which a stuck seed's far larger costs can dominate)."""
    rows, _ = table_rows(spec, out)
    lines = [(f"Seed by seed (R_av over each row's window; came down: the {CAME_DOWN_WINDOW}-episode moving median "
              f"of the training cost stays below {CAME_DOWN_COST:.0e} from that episode on; flattening: each seed's "
              "own curves, read as in the table above):"), "",
             "| trajectory | variant | seed | R_av | R_best | best evaluation (episode) | came down at | "
             "flattening: training / evaluations |",
             "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    cfgs = {(c.trajectory, c.variant, c.seed): c for c in spec.runs()}
    for (trajectory, variant), row in rows.items():
        for seed in row.seed_ids:
            one = row.on_seeds({seed})  # the row's window and statistics, on this seed alone
            down = came_down_at(one.R)
            trends = [trend_ratio(one.R), trend_ratio(eval_curve(spec, out, one)[1])]
            trend = " / ".join("too short" if r is None else f"{r:.2f} {trend_word(r)}" for r in trends)
            lines.append(f"| {trajectory} | {variant} | {seed} | {one.R_av:.1f} | {one.R_best:.1f} | "
                         f"{_best_eval_text(cfgs[(trajectory, variant, seed)], out)} | {'never' if down is None else down} | "
                         f"{trend} |")  # fmt: skip
    return "\n".join(lines) + "\n"


def best_of(episodes: np.ndarray, rewards: np.ndarray) -> tuple[float, int] | None:
    """The best evaluation as ``(reward, episode)`` (the first of equals); None where there is none."""
    if not len(episodes):
        return None
    i = int(np.argmax(rewards))
    return float(rewards[i]), int(episodes[i])


def best_eval_within(cfg: RunConfig, out: Path) -> tuple[float, int] | None:
    """A run's best deterministic evaluation over its spec's episodes (:func:`read_run_eval`), as
    ``(reward, episode)``; None before its first evaluation."""
    return best_of(*read_run_eval(cfg, out))


def _best_eval_text(cfg: RunConfig, out: Path) -> str:
    """:func:`best_eval_within` as ``"reward (episode)"``, ``"-"`` before the first evaluation."""
    best = best_eval_within(cfg, out)
    return "-" if best is None else f"{best[0]:.1f} ({best[1]})"


def resumes_within(cfg: RunConfig, out: Path) -> int:
    """How often a run resumed before its spec's end (``checkpoint/state.json``): a resume at or after
    ``cfg.episodes`` (a longer spec carrying the run on) is not this spec's. A checkpoint of a runner that
    did not record ``resumed_at`` yet counts every earlier resume as within."""
    state_file = cfg.folder(out) / "checkpoint" / "state.json"
    if not state_file.exists():
        return 0
    state = json.loads(state_file.read_text())
    return state.get("resumes", 0) - sum(1 for episode in state.get("resumed_at", []) if episode >= cfg.episodes)


def runs_table(spec: Spec, out: Path) -> str:
    """Per run that has written episodes: how far it is, its wall time (summed over resumes, from
    ``episodes.csv``), seconds per episode, resumes (:func:`resumes_within`), and its best deterministic
    evaluation; a run carried past the spec's episodes by a longer spec is read to the spec's end (finished there)."""
    lines = ["Runs (wall time summed over resumes; s/episode includes the evaluations):", "",
             "| run | episodes | finished | wall time (s) | s / episode | resumes | best evaluation (episode) |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for cfg in spec.runs():
        folder = cfg.folder(out)
        path = folder / "episodes.csv"
        if not path.exists():
            continue
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        rows = rows[: cfg.episodes]
        if not rows:
            continue
        wall = float(rows[-1]["wall_time"])
        resumes = resumes_within(cfg, out)
        finished = "yes" if len(rows) == cfg.episodes else "no"
        lines.append(
            f"| {cfg.name} | {len(rows)} | {finished} | {wall:.0f} | {wall / len(rows):.2f} | {resumes} | {_best_eval_text(cfg, out)} |"
        )
    return "\n".join(lines) + "\n"


def improvement_rate(row: Row, baseline: Row | None) -> float | None:
    """IR_n = 1 - R_av(row) / R_av(baseline); None where a row is still partial (no seed finished)."""
    if baseline is None or baseline.R_av == 0 or not (row.complete and baseline.complete):
        return None
    return 1.0 - row.R_av / baseline.R_av


def _paper_key(spec: Spec, variant: str):
    if variant == spec.baseline:
        return "DDPG"
    v = spec.variants[variant]
    hp = v.get("hyperparams", {})
    if v["algo"] != "mpqdpg" or hp.get("critic_selection", "eabe") != "eabe":
        return None
    n, m = hp.get("n_actors", 2), hp.get("n_critics", 2)
    return n if n == m else None


def markdown_table(spec: Spec, out: Path) -> str:
    rows, missing = table_rows(spec, out)
    lines = []
    for trajectory in spec.trajectories:
        base = rows.get((trajectory, spec.baseline)) if spec.baseline else None
        lines += [f"### {trajectory}", "",
                  "| variant | seeds | episodes | R_best | R_av | STD-DEV_R | IR_n | paper R_best | paper R_av | paper STD-DEV_R | paper IR_n |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
        for variant in spec.variants:
            row = rows.get((trajectory, variant))
            if row is None:
                continue
            ir = improvement_rate(row, base) if variant != spec.baseline else None
            ir_text = "-" if ir is None else f"{ir:.2f}"
            common = set(row.seed_ids) & set(base.seed_ids) if base is not None else set()
            if ir is not None and common and set(row.seed_ids) != set(base.seed_ids) and base.episodes == row.episodes:
                paired = improvement_rate(row.on_seeds(common), base.on_seeds(common))  # the same seeds on both sides
                ir_text += f" ({paired:.2f} on seed{'s' if len(common) > 1 else ''} {', '.join(map(str, sorted(common)))})"
            paper = PAPER_TABLE_I[trajectory].get(_paper_key(spec, variant))
            p = ["-"] * 4 if paper is None else [f"{v:.2f}" if v is not None else "-" for v in paper]
            episodes = f"{row.episodes}" if row.complete else f"{row.episodes} of {row.target} (unfinished)"
            lines.append(f"| {variant} | {row.seeds} | {episodes} | {row.R_best:.1f} | {row.R_av:.1f} | {row.std:.1f} | "
                         f"{ir_text} | {' | '.join(p)} |")  # fmt: skip
        lines.append("")
    if missing:
        lines += ["Missing or unfinished:", ""] + [f"- {m}" for m in missing] + [""]
    return "\n".join(lines)
