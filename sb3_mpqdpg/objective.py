"""Every controller scored by what an agent learns from: ``python -m sb3_mpqdpg.objective AGENT CONTROLLER [...]``.

    python -m sb3_mpqdpg.objective trained_agents/mpqdpg/RemusTracking-RT1-v0_1/RemusTracking-RT1-v0.zip nmpc los-pid \\
        --env RemusTracking-RT1-v0 --episodes 20 --seed 0

AGENT is a saved model as the evaluation CLI takes it (``[LABEL=][algo:]path.zip``, its env options read from
beside it); each CONTROLLER too, or a classical controller's name. Every one runs the same starts
(``reset(seed=SEED + i)``) as ``python -m sb3_mpqdpg.evaluate`` runs them, and each of its episodes is then
scored twice: by eq. (15) (what every table reports) and by AGENT's training reward
(:meth:`envs.remus_tracking.RemusTrackingEnv.training_reward` on AGENT's env options: the log cost, the precision
term), summed over the episode and discounted by AGENT's ``gamma`` from the start. The training return is the
env's reward, before any ``reward_scale`` an experiment run multiplies it by (a positive factor: the ranking
stays).

Where a controller's episodes score better than AGENT's own under AGENT's training reward, AGENT has not found
the optimum of what it learns from: a shortfall of its learning, not of the reward. Where they score worse by it
and better by eq. (15), the training reward prefers AGENT's behaviour to one eq. (15) prefers.

Prints one row per controller (means over the starts, and on how many starts it beats AGENT by each of the three
scores) and writes ``OUT/objective.csv``, one row per controller and start.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import gymnasium as gym
import numpy as np

import sb3_mpqdpg  # noqa: F401  (registers the env ids)
from envs.controllers import CONTROLLERS
from sb3_mpqdpg.evaluate import entry_name, env_kwargs_of, load_model, run_controllers, split_label
from sb3_mpqdpg.rollout import EpisodeRecord

#: The three scores of an episode: eq. (15)'s total, the training reward's sum, its return discounted from the start.
SCORES = ("paper_total", "training_sum", "training_return")


def training_rewards(record: EpisodeRecord, env: gym.Env) -> np.ndarray:
    """The reward ``env`` would have trained on at each control period of ``record`` (an episode of any controller on
    the same trajectory), from the period's eq. (15) parts."""
    base = env.unwrapped
    if getattr(base, "action_repeat", 1) != 1:
        raise ValueError(f"the agent's env holds each action for action_repeat={base.action_repeat} periods: its "
                         "rewards are per decision, not per control period; score agents with action_repeat=1")  # fmt: skip
    tracking = np.sum(record.tracking_error**2, axis=1)
    effort = -record.rewards - tracking
    return np.array([base.training_reward(float(t), float(e)) for t, e in zip(tracking, effort, strict=True)])


def scores(records: list[EpisodeRecord], env: gym.Env, gamma: float) -> list[dict[str, float]]:
    """Per episode: eq. (15)'s total, and the training reward's sum and return discounted by ``gamma`` from the start."""
    rows = []
    for record in records:
        rewards = training_rewards(record, env)
        rows.append({"paper_total": record.total_reward, "training_sum": float(rewards.sum()),
                     "training_return": float(np.dot(gamma ** np.arange(len(rewards)), rewards))})  # fmt: skip
    return rows


def objective(agent: str, controllers: list[str], env_id: str, episodes: int, seed: int,
              out: str | Path | None = "eval_output") -> dict[str, list[dict[str, float]]]:  # fmt: skip
    """Score ``agent`` and every controller on ``episodes`` starts by eq. (15) and by ``agent``'s training reward."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    model_entry = split_label(agent)[1]
    if model_entry in CONTROLLERS:
        raise ValueError(f"AGENT must be a saved model [algo:]path.zip (a classical controller has no training reward), "
                         f"got {agent!r}")  # fmt: skip
    gamma = float(load_model(model_entry).gamma)
    env = gym.make(env_id, **env_kwargs_of(agent))
    results = run_controllers([agent, *controllers], env_id, [(seed + i, None) for i in range(episodes)])
    table = {name: scores(records, env, gamma) for name, records in results.items()}
    own = table[entry_name(agent)]
    lines = [f"# {env_id}, {episodes} start(s) from seed {seed}; training reward and gamma {gamma:g} of "
             f"{entry_name(agent)}: {env.unwrapped.reward_mode}" + _reward_text(env),
             f"{'controller':32s} {'eq. (15)':>10s} {'training, sum':>14s} {'training, disc.':>16s} "
             f"  starts on which it beats the agent: eq. (15), training sum, discounted"]  # fmt: skip
    for name, rows in table.items():
        better = [sum(r[k] > o[k] for r, o in zip(rows, own, strict=True)) for k in SCORES]
        lines.append(f"{name:32s} {np.mean([r['paper_total'] for r in rows]):10.1f} "
                     f"{np.mean([r['training_sum'] for r in rows]):14.2f} {np.mean([r['training_return'] for r in rows]):16.2f} "
                     f"  {', '.join(f'{b}/{episodes}' for b in better)}")  # fmt: skip
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        with open(out / "objective.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=["controller", "seed", *SCORES])
            writer.writeheader()
            for name, rows in table.items():
                writer.writerows({"controller": name, "seed": seed + i, **row} for i, row in enumerate(rows))
        print(f"per-start scores: {out / 'objective.csv'}")
    return table


def _reward_text(env: gym.Env) -> str:
    base = env.unwrapped
    if base.reward_mode == "paper":
        return ""
    text = f" (cost_scale {base.cost_scale:g}"
    if base.precision_scale is not None:
        text += f", precision_scale {base.precision_scale:g} m, precision_weight {base.precision_weight:g}"
    return text + ")"


def main(argv: list[str] | None = None) -> dict[str, list[dict[str, float]]]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("agent", help="the saved model whose training reward scores everyone: [LABEL=][algo:]path.zip")
    parser.add_argument("controllers", nargs="+", help="controller names or saved models, as the evaluation CLI takes them")
    parser.add_argument("--env", default="RemusTracking-RT1-v0")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="eval_output")
    args = parser.parse_args(argv)
    try:
        return objective(args.agent, args.controllers, args.env, args.episodes, args.seed, args.out)
    except ValueError as exc:
        parser.error(str(exc))


if __name__ == "__main__":
    main()
