"""The robustness suite: every controller under every scenario, one table and one figure per trajectory.

    python -m sb3_mpqdpg.robustness los-pid pidnn rbf-nn nmpc "DDPG=ddpg:trained_agents/ddpg/RemusTracking-RT1-v0_1/RemusTracking-RT1-v0.zip" \\
        --env RemusTracking-RT1-v0 --episodes 20 --seed 0 --out docs/results/robustness_RT1

CONTROLLER entries are :mod:`sb3_mpqdpg.evaluate`'s (a classical controller's name, ``[LABEL=][algo:]path.zip``);
a saved model runs on the env options it was trained with, the scenario's on top. The scenarios are
:data:`envs.scenarios.SCENARIOS` (all by default, ``--scenarios NAME ...`` for some): each episode ``i`` starts from
``reset(seed=SEED + i)``, the same state in every scenario; the controllers keep the nominal model.

Writes, in OUT: ``episodes.csv`` (one row per controller, scenario and episode, written after every cell, so a
run that stops resumes where it was: cells already there are not run again), ``table.md`` (mean total reward in
eq. (15)'s units and RMS tracking error per cell; each cell's cost relative to the controller's own nominal cost)
and ``robustness.png`` (those ratios as bars). ``--table-only`` writes those two from the cells already in
``episodes.csv`` (the others marked "not run") without running any.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import os
import shlex
from collections.abc import Iterator
from pathlib import Path

import numpy as np

import sb3_mpqdpg  # noqa: F401  (registers the env ids)
from envs.scenarios import DESCRIPTIONS, SCENARIOS, scenario_kwargs
from sb3_mpqdpg.evaluate import entry_name, run_controllers
from sb3_mpqdpg.rollout import line_styles

FIELDS = ("controller", "entry", "scenario", "episode", "seed", "total_reward", "rms_error", "max_error", "diverged")


def read_rows(path: Path) -> list[dict]:
    """``episodes.csv`` as dicts of typed values ([] when it does not exist)."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        row["episode"], row["seed"] = int(row["episode"]), int(row["seed"])
        for key in ("total_reward", "rms_error", "max_error"):
            row[key] = float(row[key])
        row["diverged"] = row["diverged"] == "True"
    return rows


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    """An exclusive lock on ``path`` (a sibling ``.lock`` file) where the platform has ``fcntl``: two suites writing
    the same folder (say, another controller's cells added while NMPC's run) each keep the other's rows."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows
        yield
        return
    with open(path.with_suffix(".lock"), "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _write_rows(path: Path, rows: list[dict]) -> None:
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)  # a crash leaves the previous file whole


def run_suite(entries: list[str], env_id: str, scenarios: list[str] | None = None, episodes: int = 20, seed: int = 0,
              out: str | Path = "robustness_output", command: str = "", run: bool = True) -> list[dict]:  # fmt: skip
    """Evaluate every entry under every scenario into ``out``; returns every episode's row (see the module).
    ``run=False`` writes the table and figure from the cells already there (the others marked not run)."""
    from tqdm import tqdm

    scenarios = list(SCENARIOS) if scenarios is None else list(scenarios)
    for name in scenarios:
        scenario_kwargs(name)  # ValueError naming an unknown scenario before anything runs
    if not scenarios:
        raise ValueError("scenarios must name at least one scenario")
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    names = [entry_name(e) for e in entries]
    if len(set(names)) != len(names):
        raise ValueError(f"two controllers have the same name in {names}: give one a label, LABEL=path.zip")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "episodes.csv"
    rows = read_rows(path)
    seeds = [seed + i for i in range(episodes)]
    for row in rows:
        if row["controller"] in names and row["entry"] != entries[names.index(row["controller"])]:
            raise ValueError(f"{path} holds {row['controller']!r} as {row['entry']!r}, not {entries[names.index(row['controller'])]!r}: "
                             "use another --out or remove that file")  # fmt: skip

    def done(name: str, scenario: str) -> bool:
        have = {r["seed"] for r in rows if r["controller"] == name and r["scenario"] == scenario}
        return set(seeds) <= have

    # entry after entry (a slow controller last on the command line leaves the others' rows complete first)
    cells = [(e, n, s) for e, n in zip(entries, names, strict=True) for s in scenarios if run and not done(n, s)]

    def publish() -> list[dict]:  # the table and figure of what is there, cells not yet run marked so
        selected = [r for r in rows if r["controller"] in names and r["scenario"] in scenarios and r["seed"] in seeds]
        write_table(selected, names, scenarios, env_id, out / "table.md", command)
        plot_ratios(selected, names, scenarios, env_id, out / "robustness.png")
        return selected

    bar = tqdm(cells, unit="cell", desc=f"robustness {env_id}")
    for entry, name, scenario in bar:
        bar.set_postfix_str(f"{name} / {scenario}")
        records = run_controllers([entry], env_id, [(s, None) for s in seeds], scenario_kwargs(scenario))[name]
        with _locked(path):  # what is on disk now (another suite's cells too), with this cell's rows replaced
            rows = [r for r in read_rows(path) if not (r["controller"] == name and r["scenario"] == scenario)]
            rows += [{"controller": name, "entry": entry, "scenario": scenario, "episode": i, "seed": s,
                      "total_reward": rec.total_reward, "rms_error": rec.rms_error, "max_error": rec.max_error,
                      "diverged": rec.diverged} for i, (s, rec) in enumerate(zip(seeds, records, strict=True))]  # fmt: skip
            _write_rows(path, rows)
            publish()
    return publish()


def cell_means(rows: list[dict], name: str, scenario: str) -> tuple[float, float, int] | None:
    """Mean total reward, mean RMS error and the number of diverged episodes of one cell (None: not run)."""
    cell = [r for r in rows if r["controller"] == name and r["scenario"] == scenario]
    if not cell:
        return None
    return (float(np.mean([r["total_reward"] for r in cell])), float(np.mean([r["rms_error"] for r in cell])),
            sum(r["diverged"] for r in cell))  # fmt: skip


def ratio(rows: list[dict], name: str, scenario: str) -> float:
    """The cell's mean cost (minus its mean total reward) over the controller's own nominal mean cost (NaN where
    either is not run)."""
    cell, nominal = cell_means(rows, name, scenario), cell_means(rows, name, "nominal")
    return float("nan") if cell is None or nominal is None else cell[0] / nominal[0]


def write_table(rows: list[dict], names: list[str], scenarios: list[str], env_id: str, path: Path, command: str) -> Path:
    n = len({r["seed"] for r in rows}) if rows else 0
    lines = [f"# Robustness on {env_id}: {n} seeded starts, deterministic policies", ""]
    if command:
        lines += ["Rebuilt by:", "", "```", command, "```", ""]
    lines += ["Mean total reward (eq. 15) over the starts, and the mean RMS tracking error in m; `d` counts the "
              "episodes that left the physical envelope (diverged).", "",
              "| controller | " + " | ".join(scenarios) + " |", "|---|" + "---:|" * len(scenarios)]  # fmt: skip
    for name in names:
        cells = []
        for scenario in scenarios:
            means = cell_means(rows, name, scenario)
            if means is None:
                cells.append("not run")
                continue
            total, rms, diverged = means
            cells.append(f"{total:,.1f} ({rms:.2f} m)".replace(",", " ") + (f" d {diverged}" if diverged else ""))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    if "nominal" in scenarios:
        others = [s for s in scenarios if s != "nominal"]
        lines += ["", "Cost relative to the controller's own nominal cost (its mean total reward in the scenario over "
                  "its nominal one; 1.00: unaffected).", "",
                  "| controller | " + " | ".join(others) + " |", "|---|" + "---:|" * len(others)]  # fmt: skip
        for name in names:
            ratios = [ratio(rows, name, s) for s in others]
            lines.append(f"| {name} | " + " | ".join("not run" if np.isnan(q) else f"{q:.2f}" for q in ratios) + " |")
    lines += ["", "Scenarios (envs/scenarios.py):", ""] + [f"- `{s}`: {DESCRIPTIONS[s]}" for s in scenarios]
    path.write_text("\n".join(lines) + "\n")
    return path


def plot_ratios(rows: list[dict], names: list[str], scenarios: list[str], env_id: str, path: Path) -> Path | None:
    """Bars: each controller's cost in each scenario over its own nominal cost (log scale)."""
    others = [s for s in scenarios if s != "nominal"]
    if "nominal" not in scenarios or not others:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not np.isfinite([ratio(rows, name, s) for name in names for s in others]).any():
        return None  # no scenario cell beside its nominal one yet
    fig, ax = plt.subplots(figsize=(max(8.0, 1.3 * len(others) + 2) + 2.5, 4.5))
    width = 0.8 / len(names)
    x = np.arange(len(others))
    for i, (name, (color, _)) in enumerate(zip(names, line_styles(len(names)), strict=True)):
        ax.bar(x + (i - (len(names) - 1) / 2) * width, [ratio(rows, name, s) for s in others], width, color=color, label=name)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_yscale("log")
    ax.set_xticks(x, others, rotation=20)
    ax.set_ylabel("cost / own nominal cost")
    ax.set_title(f"{env_id}: cost under each scenario relative to the nominal one")
    ax.grid(axis="y", alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)  # beside the bars, not on them
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("controllers", nargs="+", help="controller names or saved models [LABEL=][algo:]path.zip")
    parser.add_argument("--env", default="RemusTracking-RT1-v0")
    parser.add_argument("--scenarios", nargs="+", default=None, help=f"some of {list(SCENARIOS)} (default: all)")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="robustness_output")
    parser.add_argument("--table-only", action="store_true", help="write the table and figure from the cells already run")
    args = parser.parse_args(argv)
    scenarios = ["--scenarios", *args.scenarios] if args.scenarios else []
    options = [*scenarios, "--episodes", str(args.episodes), "--seed", str(args.seed), "--out", args.out]
    command = "python -m sb3_mpqdpg.robustness " + shlex.join([*args.controllers, "--env", args.env, *options])
    try:
        run_suite(args.controllers, args.env, args.scenarios, args.episodes, args.seed, args.out, command, not args.table_only)
    except ValueError as exc:
        parser.error(str(exc))
    print(Path(args.out, "table.md").read_text(), end="")


if __name__ == "__main__":
    main()
