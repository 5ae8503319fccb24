"""Export the best agent of an experiment to ``trained_agents/`` in rl_zoo3's layout.

    python -m sb3_mpqdpg.experiments export experiments/pilot.yml --variant mpqdpg-n2 --trajectory RT1
    python -m sb3_mpqdpg.experiments export experiments/tracking.yml --variant V --trajectory Random --model final [--seed K]

Among the runs of ``variant`` on ``trajectory`` (every seed, or the one ``--seed`` names), the one whose
deterministic evaluation scored best (``best_eval.npz``) gives its model as it was at that evaluation
(``best_model.zip``). With ``--model final``, the runs that have finished compete instead by their last
evaluation, that of the model training ended with (``model.zip``), and that model is written: a fixed
training budget's policy, picked by no evaluation but the run's own at its end (a generalist's on its
random references, never on RT1 or RT2). It is written, with the optimizer moments and MPQ-DPG's optional target networks dropped and a
one-transition replay buffer (an agent to replay and evaluate; ``MPQDPG.load`` still works), to::

    trained_agents/<algo>/<env_id>_1/<env_id>.zip          # MPQDPG.load / the zoo's enjoy / evaluate
    trained_agents/<algo>/<env_id>_1/<env_id>/config.yml   # what the zoo's enjoy reads
    trained_agents/<algo>/<env_id>_1/<env_id>/args.yml     #   (env_kwargs of the run)
    trained_agents/<algo>/<env_id>_1/source.yml            # which run, which episode, its evaluation

so that ``python -m sb3_mpqdpg.zoo enjoy --algo <algo> --env <env_id> -f trained_agents --exp-id 1``
replays it, as rl-baselines3-zoo's ``rl-trained-agents``. Experiment id 1 is the env's published agent
(the demo's replay); ``--exp-id K`` writes ``<env_id>_K`` instead, for an agent kept beside it. The written agent is loaded back and run
once from the trajectory's fixed start (``envs.trajectories.FIXED_STARTS``); that replay's total
reward and RMS error go into ``source.yml``, and ``trained_agents/README.md`` is rewritten as an
index of every agent there.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from sb3_mpqdpg.algorithms import algorithm_class
from sb3_mpqdpg.evaluate import save_env_kwargs
from sb3_mpqdpg.experiments.folders import best_evaluated, is_finished, read_rows_upto
from sb3_mpqdpg.experiments.training import run_env_kwargs
from sb3_mpqdpg.experiments.spec import RunConfig, Spec


#: the zoo's experiment id of the published agent of an env (``enjoy --exp-id 1``, the demo's replay);
#: other ids hold agents kept beside it (e.g. the n = 4 agent of the fixed-start comparison)
AGENT_EXP_ID = 1


def agent_folder(to: str | Path, algo: str, env_id: str, exp_id: int = AGENT_EXP_ID) -> Path:
    """Where ``export_agent`` writes one agent."""
    return Path(to) / algo / f"{env_id}_{exp_id}"


def find_agents(to: str | Path, env_id: str | None = None, exp_id: int | None = AGENT_EXP_ID,
                algo: str | None = None) -> list[Path]:  # fmt: skip
    """The agents' ``.zip`` files under ``to`` in :func:`agent_folder`'s layout, for ``env_id``,
    ``exp_id`` and ``algo`` (``None``: every env, id, algorithm); sorted by path."""
    found = []
    for folder in sorted(Path(to).glob("*/*_*")):
        env, _, exp = folder.name.rpartition("_")
        if (
            not exp.isdigit()
            or env_id not in (None, env)
            or exp_id not in (None, int(exp))
            or algo not in (None, folder.parent.name)
        ):
            continue
        zip_path = agent_folder(to, folder.parent.name, env, int(exp)) / f"{env}.zip"
        if zip_path.exists():
            found.append(zip_path)
    return found


#: which model of a run ``export`` writes: the best-evaluated one (``best_model.zip``) or the one training ended
#: with (``model.zip``)
MODELS = ("best", "final")
MODEL_FILES = {"best": "best_model.zip", "final": "model.zip"}


def best_run(spec: Spec, out: Path, variant: str, trajectory: str, model: str = "best",
             seed: int | None = None) -> tuple[RunConfig, dict[str, Any]]:  # fmt: skip
    """The run of ``variant`` on ``trajectory`` (of seed ``seed``; None: any) whose ``model`` (see
    :data:`MODELS`) was evaluated best, with that evaluation's ``eval_reward`` and ``episode``."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {list(MODELS)}, got {model!r}")
    if variant not in spec.variants:
        raise ValueError(f"variant {variant!r} is not in spec {spec.name!r} (it has {sorted(spec.variants)})")
    cfgs = [c for c in spec.runs() if c.variant == variant and c.trajectory == trajectory]
    if not cfgs:
        raise ValueError(f"spec {spec.name!r} does not run {variant!r} on trajectory {trajectory!r}")
    if seed is not None:
        seeds = sorted(c.seed for c in cfgs)
        cfgs = [c for c in cfgs if c.seed == seed and not isinstance(seed, bool)]
        if not cfgs:
            raise ValueError(f"seed must be one of the seeds {variant!r} runs on {trajectory} ({seeds}), got {seed!r}")
    if model == "best":
        found = best_evaluated(cfgs, out)
        if found is None:
            raise ValueError(f"no run of {variant!r} on {trajectory} in {out} has been evaluated yet")
        cfg, best = found
        info = {"eval_reward": float(best["eval_reward"]), "episode": int(best["episode"])}
    else:
        finals = [(cfg, last) for cfg in cfgs if is_finished(cfg, out) and (last := _last_evaluation(cfg, out))]
        if not finals:
            raise ValueError(f"no run of {variant!r} on {trajectory} in {out} has finished yet (--model final "
                             f"exports a finished run's last model)")  # fmt: skip
        cfg, info = max(finals, key=lambda item: item[1]["eval_reward"])
    model_file = cfg.folder(out) / MODEL_FILES[model]
    if not model_file.exists():  # a clone of the results: git keeps no models
        raise ValueError(f"{cfg.name} scored best ({info['eval_reward']:.1f} at episode {info['episode']}) but "
                         f"{model_file} is not here: export on the machine that trained it")  # fmt: skip
    return cfg, info


def _last_evaluation(cfg: RunConfig, out: Path) -> dict[str, Any] | None:
    """A finished run's evaluation of its final model: ``eval.csv``'s row of the episode ``done.json`` records
    (the runner evaluates at the last episode); None where that row is missing."""
    folder = cfg.folder(out)
    episodes = json.loads((folder / "done.json").read_text())["episodes"]
    rows = [r for r in read_rows_upto(folder / "eval.csv", episodes) if int(r["episode"]) == episodes]
    if not rows:
        return None
    return {"eval_reward": float(rows[-1]["eval_reward"]), "episode": episodes}


def export_agent(spec: Spec, out: str | Path, variant: str, trajectory: str, to: str | Path = "trained_agents",
                 exp_id: int = AGENT_EXP_ID, model: str = "best", seed: int | None = None) -> Path:  # fmt: skip
    """Write the best agent of ``variant`` on ``trajectory`` (see the module docstring; ``model`` and ``seed`` as
    :func:`best_run`'s) as the zoo's experiment ``exp_id`` (1: the env's published agent); return its zip."""
    if not (isinstance(exp_id, int) and exp_id >= 1):
        raise ValueError(f"exp_id must be an integer >= 1, got {exp_id!r}")
    from sb3_mpqdpg.common.saving import save_policy_only

    out = Path(out)
    cfg, info = best_run(spec, out, variant, trajectory, model, seed)
    agent = algorithm_class(cfg.algo).load(cfg.folder(out) / MODEL_FILES[model], device="cpu", buffer_size=1)
    folder = agent_folder(to, cfg.algo, cfg.env_id, exp_id)
    (folder / cfg.env_id).mkdir(parents=True, exist_ok=True)
    path = folder / f"{cfg.env_id}.zip"
    save_policy_only(agent, path, targets=False)  # acting needs neither Adam's moments nor target networks
    (folder / cfg.env_id / "config.yml").write_text(yaml.safe_dump({"normalize": False}))
    save_env_kwargs(path, run_env_kwargs(cfg))
    state_file = cfg.folder(out) / "checkpoint" / "state.json"
    state = json.loads(state_file.read_text()) if state_file.exists() else {}
    source = {
        "spec": spec.name,
        "variant": variant,
        "algo": cfg.algo,
        "conf": Path(cfg.conf).name,
        "hyperparams": cfg.hyperparams,
        "reward_scale": cfg.reward_scale,
        "trajectory": trajectory,
        "seed": cfg.seed,
        "model": model,
        "episode": info["episode"],
        "timesteps": int(agent.num_timesteps),
        "eval_reward": info["eval_reward"],
        "eval_episodes": cfg.eval_episodes,
        "run_episodes_so_far": state.get("episodes"),
    }
    source["fixed_start_replay"] = _replay(cfg, path)
    (folder / "source.yml").write_text(yaml.safe_dump(source, sort_keys=False))
    write_index(to)
    return path


def _replay(cfg: RunConfig, path: Path) -> dict[str, float]:
    """Load the written agent back and run it once, deterministically, from the fixed start (a generalist trained
    on random references: from ``reset(seed=0)``, its reference and start drawn from seed 0), on its formulation
    without the disturbances it may have been trained under (the nominal task, as every agent's replay)."""
    import gymnasium as gym

    from envs.disturbances import without_disturbances
    from envs.trajectories import FIXED_STARTS
    from sb3_mpqdpg.rollout import run_episode

    agent = algorithm_class(cfg.algo).load(path, device="cpu")
    record = run_episode(
        agent,
        gym.make(cfg.env_id, **without_disturbances(run_env_kwargs(cfg))),
        seed=0,
        options=FIXED_STARTS.get(cfg.trajectory),
    )
    return {key: round(float(value), 3) for key, value in record.summary().items()}


def write_index(to: str | Path) -> Path:
    """``README.md`` of the agents folder: one row per agent, from its ``source.yml``."""
    to = Path(to)
    lines = ["# Trained agents", "",
             "Written by `python -m sb3_mpqdpg.experiments export SPEC --variant V --trajectory T [--exp-id K] [--model final]` (do not edit",
             "by hand: the next export rewrites this file). Experiment id 1 (`ALGO/ENV_1/`) is the algorithm's published",
             "agent for the env; `make demo MODE=replay` replays MPQ-DPG's (`DEMO_ARGS=\"--trajectory RT2\"`; `--algo ddpg_paper`",
             "the DDPG baseline's; `--exp-id K` another id); any of them with",
             "`python -m sb3_mpqdpg.zoo enjoy --algo ALGO --env ENV -f trained_agents --exp-id K --no-render`, or",
             "`python -m sb3_mpqdpg.evaluate ALGO:PATH.zip los-pid --env ENV`. Fixed start: `envs.trajectories.FIXED_STARTS`",
             "(`RemusTracking-Random-v0`: `reset(seed=0)`, its reference and start drawn from seed 0).", "",
             ("| agent | spec / variant / seed | training episode | its evaluation in training (mean over the run's eval starts; "
              "the run's best, or its last where the episode says final) "
              "| fixed-start replay: total reward | RMS error (m) |"),
             "|---|---|---|---|---|---|"]  # fmt: skip
    for zip_path in find_agents(to, exp_id=None):
        source_file = zip_path.parent / "source.yml"
        if not source_file.exists():
            continue
        src = yaml.safe_load(source_file.read_text())
        replay = src.get("fixed_start_replay", {})
        final = " (final)" if src.get("model") == "final" else ""
        lines.append(f"| `{zip_path.relative_to(to)}` | {src['spec']} / {src['variant']} / {src['seed']} | {src['episode']}{final} | "
                     f"{src['eval_reward']:.1f} | {replay.get('total_reward', float('nan')):.1f} | {replay.get('rms_error', float('nan')):.3f} |")  # fmt: skip
    index = to / "README.md"
    index.write_text("\n".join(lines) + "\n")
    return index
