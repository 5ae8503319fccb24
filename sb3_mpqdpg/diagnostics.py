"""How saturated a trained agent's actors are: ``python -m sb3_mpqdpg.diagnostics MODEL [MODEL ...]``.

    python -m sb3_mpqdpg.diagnostics trained_agents/mpqdpg/RemusTracking-RT2-v0_1/RemusTracking-RT2-v0.zip --env RemusTracking-RT2-v0
    python -m sb3_mpqdpg.diagnostics "DDPG=ddpg_paper:runs/best_model.zip" --samples 2000

A MODEL is a saved SB3 model as the evaluation CLI takes it (``path.zip`` loads as MPQDPG,
``ddpg:``/``td3:``/``ddpg_paper:path.zip`` the others, ``LABEL=...`` names it). For each model the
actors' outputs (the normalised action in [-1, 1]: tanh, or linear and clipped with MPQDPG's
``action_bounding="inverting-gradients"``) are read on two sets of observations: the ones its own
deterministic episode visits from a fixed start, and uniform random ones over the observation
space. Per actor and for the policy that acts (eq. (19): the mean of the actors; DDPG's single
actor), it prints the fraction of outputs with |a| > 0.99 per action component (a saturated tanh
passes almost no gradient back: such an actor comes back slowly, if at all), the mean output, and
the range the policy can command. An actor at -1 everywhere, say, leaves the mean of two actors no
positive thrust at all.

    python -m sb3_mpqdpg.diagnostics --snapshots experiments/results/publish/RT1/mpqdpg-n4/seed_0

reads a run's policy snapshots (``snapshots/episode_<k>.zip``, written by the experiment runner
every ``snapshot_every`` episodes; the run's ``config.json`` names its algorithm and trajectory) and
prints one line per snapshot: each actor's saturation (thrust/rudder) on its own episode from the
fixed start, and the range of the acting policy's rudder there.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th

import sb3_mpqdpg  # noqa: F401  (registers the env ids)
from envs.trajectories import FIXED_STARTS, PAPER_FIXED_START
from sb3_mpqdpg.evaluate import env_kwargs_of, load_model, parse_start, split_label
from sb3_mpqdpg.rollout import run_episode
from sb3_mpqdpg.experiments.folders import find_snapshots, recorded_config
from sb3_mpqdpg.experiments.training import run_env_kwargs
from sb3_mpqdpg.experiments.checkpoints import write_text_atomic
from sb3_mpqdpg.mpqdpg.mpqdpg import SATURATION_LEVEL


def actor_outputs(model: Any, observations: np.ndarray) -> np.ndarray:
    """Every actor's output ``[n, B, action_dim]`` on ``observations [B, obs_dim]`` (n = 1 for
    SB3's DDPG and TD3); the policy that acts is their mean (eq. 19) for MPQ-DPG."""
    obs, _ = model.policy.obs_to_tensor(np.asarray(observations, dtype=np.float32))
    with th.no_grad():
        if hasattr(model.policy, "features"):  # MPQDPGPolicy: the ensemble shares the features
            out = model.actor(model.policy.features(obs))
        else:
            out = model.actor(obs).unsqueeze(0)
    return out.cpu().numpy()


def saturation_rows(outputs: np.ndarray, level: float = SATURATION_LEVEL) -> list[dict[str, Any]]:
    """One row per actor and one for their mean: per action component, the fraction with |a| > level,
    the mean and the range of the outputs."""
    members = [(f"actor {i}", a) for i, a in enumerate(outputs)] if len(outputs) > 1 else []
    rows = []
    for name, a in [*members, ("policy (mean of actors)" if members else "policy", outputs.mean(axis=0))]:
        rows.append({
            "who": name,
            "saturated": (np.abs(a) > level).mean(axis=0),
            "mean": a.mean(axis=0),
            "low": a.min(axis=0),
            "high": a.max(axis=0),
        })  # fmt: skip
    return rows


def diagnose(entry: str, env_id: str, start: dict | None, samples: int, seed: int,
             env_kwargs: dict[str, Any] | None = None) -> dict[str, list[dict[str, Any]]]:  # fmt: skip
    """The saturation rows of one saved model (``[algo:]path.zip``) on its own episode and on uniform
    random observations, on the env options it was trained with (``env_kwargs``; by default those
    saved beside it, as ``evaluate`` reads them)."""
    model = load_model(entry)
    env = gym.make(env_id, **(env_kwargs_of(entry) if env_kwargs is None else env_kwargs))
    record = run_episode(model, env, seed=seed, options=start)
    space = env.observation_space
    rng = np.random.default_rng(seed)
    random_obs = rng.uniform(np.maximum(space.low, -1e3), np.minimum(space.high, 1e3), size=(samples, *space.shape))
    return {
        "own episode": saturation_rows(actor_outputs(model, record.observations)),
        f"{samples} random observations": saturation_rows(actor_outputs(model, random_obs)),
    }


def markdown(label: str, result: dict[str, list[dict[str, Any]]], level: float = SATURATION_LEVEL) -> str:
    lines = [f"### {label}", "", f"(saturated: actor output beyond +-{level})", "",
             "| observations | who | thrust saturated | rudder saturated | mean thrust | mean rudder | thrust range | rudder range |",
             "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for source, rows in result.items():
        for r in rows:
            s, m, lo, hi = r["saturated"], r["mean"], r["low"], r["high"]
            lines.append(f"| {source} | {r['who']} | {100 * s[0]:.0f} % | {100 * s[1]:.0f} % | {m[0]:+.2f} | {m[1]:+.2f} | "
                         f"[{lo[0]:+.2f}, {hi[0]:+.2f}] | [{lo[1]:+.2f}, {hi[1]:+.2f}] |")  # fmt: skip
    return "\n".join(lines)


READING_FILE = "saturation.md"  # a run's reading of its snapshots from the fixed start, kept in snapshots/


def _cached_rows(run_folder: Path) -> dict[int, tuple[str, float]]:
    """The rows of ``snapshots/saturation.md`` that are still the run's, by episode, each with the
    time it was read (the cache's mtime; -inf where this module is newer than the cache: a snapshot
    still here is read again), none past the run's checkpoint (snapshots taken after it are taken
    again when the run resumes)."""
    cache = run_folder / "snapshots" / READING_FILE
    if not cache.exists():
        return {}
    mtime = cache.stat().st_mtime
    if Path(__file__).stat().st_mtime > mtime:
        mtime = -math.inf
    state_file = run_folder / "checkpoint" / "state.json"
    last = json.loads(state_file.read_text())["episodes"] if state_file.exists() else math.inf
    rows = {}
    for line in cache.read_text().splitlines():
        first = line.split("|")[1].strip() if line.startswith("| ") else ""
        if first.isdigit() and int(first) <= last:
            rows[int(first)] = (line, mtime)
    return rows


def over_training(
    run_folder: str | Path, start: dict | str | None = "fixed", samples: int = 200, seed: int = 0, update_cache: bool = False
) -> str:
    """A markdown table of a run's snapshots (see the module docstring), each one's own episode from
    ``start``: ``"fixed"`` (the trajectory's fixed start), a start dict, or None (a random start).

    ``update_cache`` (fixed start only): read only the snapshots that ``snapshots/saturation.md``
    has no row for or that are newer than it, keep its rows for snapshots no longer here (a clone,
    or a run carried to another machine without its early snapshots), and write the table there.
    """
    run_folder = Path(run_folder).expanduser()
    config_file = run_folder / "config.json"
    if not config_file.exists():
        raise ValueError(f"{run_folder} is not an experiment run folder (no config.json)")
    if update_cache and start != "fixed":
        raise ValueError(f"update_cache keeps the reading from the fixed start only, got start={start!r}")
    config = recorded_config(run_folder)
    snapshots = find_snapshots(run_folder)
    cached = _cached_rows(run_folder) if update_cache else {}
    if not snapshots and not cached:
        raise ValueError(f"{run_folder} has no snapshots/episode_<k>.zip (run its spec with snapshot_every > 0)")
    env_id, env_kwargs = config.env_id, run_env_kwargs(config)
    where = "the fixed start" if start == "fixed" else "a random start" if start is None else f"{start}"
    if start == "fixed":
        start = FIXED_STARTS.get(config.trajectory, PAPER_FIXED_START)
    lines = [f"### {config.trajectory} / {config.variant} / seed {config.seed}", "",
             f"(own episode from {where}; saturated: actor output beyond +-{SATURATION_LEVEL})", "",
             "| episode | actors' saturation, thrust/rudder % (per actor) | policy rudder range |", "|---|---|---|"]  # fmt: skip
    table = {episode: line for episode, (line, _) in cached.items()}
    for episode, path in snapshots:
        if episode in cached and path.stat().st_mtime <= cached[episode][1]:
            continue  # read already, and not taken again since
        rows = diagnose(f"{config.algo}:{path}", env_id, start, samples, seed, env_kwargs)["own episode"]
        actors = ", ".join(f"{100 * r['saturated'][0]:.0f}/{100 * r['saturated'][1]:.0f}" for r in rows[:-1] or rows)
        policy = rows[-1]
        table[episode] = f"| {episode} | {actors} | [{policy['low'][1]:+.2f}, {policy['high'][1]:+.2f}] |"
    text = "\n".join([*lines, *(table[k] for k in sorted(table))])
    if update_cache:
        write_text_atomic(run_folder / "snapshots" / READING_FILE, text + "\n")
    return text


def main(argv: list[str] | None = None) -> dict[str, dict[str, list[dict[str, Any]]]]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("models", nargs="*", help="saved models [LABEL=][algo:]path.zip")
    parser.add_argument("--snapshots", metavar="RUN_FOLDER", help="an experiment run's folder: one line per policy snapshot")
    parser.add_argument("--update-cache", action="store_true",
                        help="with --snapshots: read only the snapshots its snapshots/saturation.md lacks (or newer than it), "
                             "keep its rows for snapshots no longer there, and write it")  # fmt: skip
    parser.add_argument("--env", default="RemusTracking-RT1-v0")
    parser.add_argument("--start", default="fixed",
                        help="'fixed' (the trajectory's fixed start, default), 'paper', 'random' or x,y,psi,u,v,r")  # fmt: skip
    parser.add_argument("--samples", type=int, default=5000, help="uniform random observations (default 5000)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.samples < 1:
        parser.error(f"--samples must be >= 1, got {args.samples}")
    if not args.models and not args.snapshots:
        parser.error("give saved models, or --snapshots RUN_FOLDER")
    try:
        if args.snapshots:
            start = "fixed" if args.start == "fixed" else parse_start(args.start)
            print(over_training(args.snapshots, start, args.samples, args.seed, update_cache=args.update_cache))
            if not args.models:
                return {}
        if args.start == "fixed":
            trajectory = gym.make(args.env).unwrapped.trajectory_name
            start = FIXED_STARTS.get(trajectory, PAPER_FIXED_START)
        else:
            start = parse_start(args.start)
        results = {}
        for entry in args.models:
            label, path = split_label(entry)
            label = label or entry
            results[label] = diagnose(path, args.env, start, args.samples, args.seed)
            print(markdown(label, results[label]), end="\n\n")
    except ValueError as exc:
        parser.error(str(exc))
    return results


if __name__ == "__main__":
    main()
