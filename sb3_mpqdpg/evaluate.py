"""One evaluation path for every controller: ``python -m sb3_mpqdpg.evaluate CONTROLLER [CONTROLLER ...]``.

    python -m sb3_mpqdpg.evaluate los-pid pidnn rbf-nn nmpc --env RemusTracking-RT1-v0 --episodes 20 --seed 0
    python -m sb3_mpqdpg.evaluate demo_output/mpqdpg_RT1.zip los-pid --start paper --ts 0.02 --out eval_output

A CONTROLLER is a classical controller's name (``los-pid``, ``pidnn``, ``rbf-nn``, ``nmpc``) or a saved
SB3 model (``path.zip``, loaded as MPQDPG; ``ddpg:path.zip``, ``td3:path.zip``, ``ddpg_paper:path.zip``
for the others; ``LABEL=path.zip`` names it in the table and figure). Episode i starts from ``reset(seed=SEED + i)`` (the paper's random starts), or from
a fixed state with ``--start paper`` (eta = [16, -1, pi/3], phi = [1, 0.1, 0]) or
``--start x,y,psi,u,v,r``. ``--ts`` changes the control period (the episode stays 100 s long).
``--scenario NAME`` evaluates under one of :data:`envs.scenarios.SCENARIOS` (a current, model uncertainty,
sensor noise, actuator limits: the same starts, the controllers keep the nominal model);
``python -m sb3_mpqdpg.robustness`` runs all of them into one table.

A saved model runs on the env options it was trained with (its observation and training reward, e.g. the
tracking formulation; not the disturbances of a robust agent's training: the scenario sets those), read from
beside it: ``<folder>/<env>/args.yml`` (rl_zoo3's and ``trained_agents/``'s layout) or ``config.json`` (an
experiment run's folder); the classical controllers run on the plain env. On ``RemusTracking-Random-v0`` every
controller draws the references and starts the saved agents were trained on (their ``random_*`` options, which
must agree), so episode i is the same reference for all.
Every total is eq. (15)'s, whatever the agent learned from, so all rows compare like with like.

Prints, per controller: total reward (mean, std, best), RMS and max tracking error, control effort
(mean |thrust|, mean |rudder|) and the time spent in saturation; writes that table to ``OUT/table.txt``,
``OUT/summary.csv`` (one row per episode, with eq. (15)'s tracking and effort parts of the cost and the error once
the start's transient is over: its RMS, the mean lag behind the reference point and the mean cross-track offset;
:meth:`sb3_mpqdpg.rollout.EpisodeRecord.settled`), ``OUT/phases.csv`` and ``OUT/phases.png`` (where along the episode
the error is: per 10 s over all the starts, the RMS error, lag and offset and the tracking cost;
:func:`sb3_mpqdpg.rollout.phases`) and ``OUT/<env>.png``, the paper-style figure of every controller's first
episode in one set of panels (as Figs. 9-12).
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import sb3_mpqdpg  # noqa: F401  (registers the env ids)
from envs.disturbances import without_disturbances
from envs.remus_tracking import random_reference_options
from envs.scenarios import SCENARIOS, scenario_kwargs
from envs.trajectories import PAPER_FIXED_START
from sb3_mpqdpg.algorithms import ALGORITHM_NAMES, algorithm_class
from sb3_mpqdpg.callbacks import episode_metrics
from envs.controllers import CONTROLLERS, make_controller
from sb3_mpqdpg.rollout import EpisodeRecord, phases, plot_episodes, plot_phases, run_episodes


#: the ``algo:`` prefixes of a saved model (no prefix: MPQDPG)
ALGOS = ALGORITHM_NAMES


def split_algo(entry: str) -> tuple[str, str]:
    """``[algo:]path.zip`` to ``(algo, path)``; no known prefix: ``("mpqdpg", entry)``."""
    algo, _, path = entry.partition(":")
    return (algo, path) if algo in ALGOS and path else ("mpqdpg", entry)


def load_model(entry: str) -> Any:
    """``[algo:]path.zip`` to a loaded SB3 model (MPQDPG by default)."""
    algo, path = split_algo(entry)
    if not Path(path).exists() and not Path(path + ".zip").exists():
        raise ValueError(f"no saved model at {path!r} (and {entry!r} is not a controller: {sorted(CONTROLLERS)})")
    return algorithm_class(algo).load(path, device="cpu")


def saved_env_kwargs(path: str | Path) -> dict[str, Any]:
    """The env options a saved model was trained with, from beside it (``{}`` where nothing is saved)."""
    import yaml

    path = Path(path if str(path).endswith(".zip") else f"{path}.zip")
    args = path.parent / path.stem / "args.yml"  # rl_zoo3: <folder>/<env>.zip beside <folder>/<env>/args.yml
    if args.exists():
        loaded = yaml.load(args.read_text(), Loader=yaml.UnsafeLoader) or {}  # rl_zoo3 writes an OrderedDict
        return dict(loaded.get("env_kwargs") or {})
    if (path.parent / "config.json").exists():  # an experiment run's folder (model.zip, best_model.zip)
        from sb3_mpqdpg.experiments.folders import recorded_config
        from sb3_mpqdpg.experiments.training import run_env_kwargs

        return run_env_kwargs(recorded_config(path.parent))
    return {}


def save_env_kwargs(path: str | Path, env_kwargs: dict[str, Any] | None) -> Path:
    """Write the env options a saved model was trained with where :func:`saved_env_kwargs` (and rl_zoo3's
    ``enjoy``) read them: ``<folder>/<stem>/args.yml`` beside ``<folder>/<stem>.zip``."""
    import yaml

    path = Path(path if str(path).endswith(".zip") else f"{path}.zip")
    args = path.parent / path.stem / "args.yml"
    args.parent.mkdir(parents=True, exist_ok=True)
    args.write_text(yaml.safe_dump({"env_kwargs": dict(env_kwargs or {}) or None}))
    return args


def env_kwargs_of(entry: str) -> dict[str, Any]:
    """What ``gym.make`` needs besides the env id for a CONTROLLER: a saved model's own options (its formulation:
    observation, reward; not the disturbances it may have been trained under, which a scenario sets), or none."""
    unlabelled = split_label(entry)[1]
    path = split_algo(unlabelled)[1]
    if unlabelled in CONTROLLERS or not (Path(path).exists() or Path(path + ".zip").exists()):
        return {}
    return without_disturbances(saved_env_kwargs(path))


def split_label(entry: str) -> tuple[str | None, str]:
    """``LABEL=[algo:]path.zip`` to ``(LABEL, "[algo:]path.zip")``; ``(None, entry)`` without a label.
    The label may itself hold ``=`` (``"n=4=agent.zip"``): the split is at the first ``=`` after which
    a saved model exists, else at the first ``=``."""
    positions = [i for i, char in enumerate(entry) if char == "="]
    for i in positions:
        path = split_algo(entry[i + 1 :])[1]
        if Path(path).exists() or Path(path + ".zip").exists():
            return entry[:i], entry[i + 1 :]
    return (entry[: positions[0]], entry[positions[0] + 1 :]) if positions else (None, entry)


def entry_name(entry: str) -> str:
    """The name a CONTROLLER entry has in tables and figures: its LABEL, a controller's name, a model's file stem."""
    label = split_label(entry)[0]
    if label is not None:
        return label
    return entry if entry in CONTROLLERS else Path(entry.split(":")[-1]).stem


def build(entry: str, env: gym.Env) -> tuple[str, Any]:
    label, path = split_label(entry)
    if label is not None:  # LABEL=[algo:]path.zip names a saved model in the tables and figures
        return label, build(path, env)[1]
    if entry in CONTROLLERS:
        return entry, make_controller(entry, env)
    if entry.endswith(".zip") or ":" in entry or Path(entry + ".zip").exists():
        model = load_model(entry)
        if model.observation_space.shape != env.observation_space.shape:
            raise ValueError(f"{entry}: the model takes observations of shape {model.observation_space.shape}, the env "
                             f"gives {env.observation_space.shape}: save its env options beside it (args.yml)")  # fmt: skip
        return entry_name(entry), model
    raise ValueError(f"unknown controller {entry!r}: use one of {sorted(CONTROLLERS)} or a saved model path.zip")


def parse_start(text: str | None) -> dict | None:
    if text is None or text == "random":
        return None
    if text == "paper":
        return PAPER_FIXED_START
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 6 or not all(map(math.isfinite, values)):
        raise ValueError(f"--start must be 'random', 'paper' or six numbers x,y,psi,u,v,r; got {text!r}")
    return {"eta": values[:3], "phi": values[3:]}


def shared_reference_options(saved: dict[str, dict[str, Any]], env_id: str) -> dict[str, Any]:
    """On an env id with random references (``RemusTracking-Random-v0``): the options that say which reference
    and start each seed draws (:data:`envs.remus_tracking.RANDOM_REFERENCE_OPTIONS`) of the saved models among
    ``saved`` (each CONTROLLER entry's :func:`env_kwargs_of`), for every entry, so the classical controllers track the references the agents do (none: the env's
    defaults). A ValueError if two saved models were trained on different ones. Other env ids: none."""
    if gym.spec(env_id).kwargs.get("trajectory") != "random":
        return {}
    found: dict[str, dict[str, Any]] = {}
    for entry, env_kwargs in saved.items():
        if split_label(entry)[1] not in CONTROLLERS:
            found[entry_name(entry)] = random_reference_options(env_kwargs)
    distinct: list[dict[str, Any]] = []
    for options in found.values():
        if options not in distinct:
            distinct.append(options)
    if len(distinct) > 1:
        raise ValueError(f"the saved models were trained on different random references ({found}): on {env_id} their "
                         f"seeds draw different references and starts; evaluate them one at a time")  # fmt: skip
    return distinct[0] if distinct else {}


def run_controllers(entries: list[str], env_id: str, starts: list[tuple[int | None, dict | None]],
                    env_kwargs: dict[str, Any] | None = None) -> dict[str, list[EpisodeRecord]]:  # fmt: skip
    """Every CONTROLLER entry's episodes from ``starts``, each on ``env_id`` with its own saved options and
    ``env_kwargs`` (a scenario's, a control period) on top, keyed by its name. On the random references every
    entry draws the saved models' references (:func:`shared_reference_options`)."""
    results: dict[str, list[EpisodeRecord]] = {}
    saved = {entry: env_kwargs_of(entry) for entry in entries}
    references = shared_reference_options(saved, env_id)
    for entry in entries:
        env = gym.make(env_id, **{**saved[entry], **references, **(env_kwargs or {})})
        name, controller = build(entry, env)
        if name in results:
            raise ValueError(f"two controllers are named {name!r}: give one a label, LABEL=path.zip")
        results[name] = run_episodes(controller, env, starts)
    return results


def evaluate(entries: list[str], env_id: str, episodes: int, seed: int, start: dict | None = None,
             ts: float | None = None, out: str | Path | None = "eval_output", plot: bool = True,
             scenario: str = "nominal") -> dict[str, list[EpisodeRecord]]:  # fmt: skip
    """Run every controller for ``episodes`` episodes on the same starts (under ``scenario``); print, save and plot."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    env_kwargs = {} if ts is None else {"Ts": ts, "episode_steps": round(100.0 / ts)}
    env_kwargs.update(scenario_kwargs(scenario))
    results = run_controllers(entries, env_id, [(seed + i, start) for i in range(episodes)], env_kwargs)
    space = gym.make(env_id, **env_kwargs).action_space
    low, high = space.low.astype(np.float64), space.high.astype(np.float64)
    rows = []
    header = (f"{'controller':14s} {'reward mean':>12s} {'std':>9s} {'best':>10s} {'RMS e (m)':>10s} {'max e (m)':>10s} "
              f"{'|thrust| N':>10s} {'|rudder| deg':>12s} {'sat. thrust':>11s} {'sat. rudder':>11s}")  # fmt: skip
    table = [f"# {env_id}, {episodes} episode(s), seed {seed}, start {'random' if start is None else start}"
             + ("" if ts is None else f", Ts {ts} s") + ("" if scenario == "nominal" else f", scenario {scenario}"),
             header]  # fmt: skip
    for name, records in results.items():
        metrics = [episode_metrics(r.tracking_error, r.tau, low, high) for r in records]
        totals = np.array([r.total_reward for r in records])
        for i, (r, m) in enumerate(zip(records, metrics, strict=True)):
            rows.append({"controller": name, "episode": i, "seed": seed + i, "total_reward": r.total_reward, **m,
                         "tracking_cost": r.tracking_cost, "effort_cost": r.effort_cost, **r.settled(),
                         "diverged": r.diverged})  # fmt: skip
        mean = {k: float(np.mean([m[k] for m in metrics])) for k in metrics[0]}
        table.append(f"{name:14s} {totals.mean():12.1f} {totals.std():9.1f} {totals.max():10.1f} {mean['rms_error']:10.3f} "
              f"{max(m['max_error'] for m in metrics):10.2f} {mean['mean_abs_thrust']:10.2f} "
              f"{math.degrees(mean['mean_abs_rudder']):12.2f} {100 * mean['thrust_saturation_fraction']:10.1f}% "
              f"{100 * mean['rudder_saturation_fraction']:10.1f}%")  # fmt: skip
    text = "\n".join(table) + "\n"
    print(text, end="")
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "table.txt").write_text(text)
        with open(out / "summary.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        phase_rows = {name: phases(records) for name, records in results.items()}
        with open(out / "phases.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=["controller", *next(iter(phase_rows.values()))[0]])
            writer.writeheader()
            writer.writerows({"controller": name, **row} for name, rows_ in phase_rows.items() for row in rows_)
        if plot:
            plot_phases(phase_rows, out / "phases.png", title=f"{env_id}: error along the episode, {episodes} start(s)")
            figure = plot_episodes({name: recs[0] for name, recs in results.items()}, out / f"{env_id}.png",
                                   title=f"{env_id}: " + (f"first episode (seed {seed})" if start is None else "fixed start"))  # fmt: skip
            print(f"figure: {figure}")
        print(f"per-episode results: {out / 'summary.csv'}; table: {out / 'table.txt'}; error by 10 s of the "
              f"episode: {out / 'phases.csv'}")  # fmt: skip
    return results


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument(
        "controllers", nargs="+", help=f"controller names {sorted(CONTROLLERS)} or saved models [algo:]path.zip"
    )
    parser.add_argument("--env", default="RemusTracking-RT1-v0")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--start", default="random", help="'random' (default), 'paper' or x,y,psi,u,v,r")
    parser.add_argument("--ts", type=float, default=None, help="control period in s (default: the env's 0.1)")
    parser.add_argument("--scenario", default="nominal", help=f"one of {list(SCENARIOS)} (default: nominal)")
    parser.add_argument("--out", default="eval_output")
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args(argv)
    try:
        evaluate(args.controllers, args.env, args.episodes, args.seed, parse_start(args.start), args.ts, args.out,
                 plot=not args.no_plot, scenario=args.scenario)  # fmt: skip
    except ValueError as exc:
        parser.error(str(exc))


if __name__ == "__main__":
    main()
