"""The main job (``make demo``): train MPQ-DPG on the REMUS RT1 task, evaluate it and plot it.

    python -m sb3_mpqdpg.demo [--timesteps 120000] [--trajectory RT1] [--conf zoo_configs/mpqdpg_tracking.yml]
                              [--n-actors 2] [--n-critics 2] [--out demo_output] [--seed 0] [--threads 1] [--resume]
                              [--select-every 10000] [--select-starts 20]
    python -m sb3_mpqdpg.demo --replay [--trajectory RT1] [--agents trained_agents] [--algo mpqdpg] [--exp-id 1]   # make demo MODE=replay

``--replay`` trains nothing: it loads the MPQ-DPG agent published in ``trained_agents/`` for the
trajectory (written by ``python -m sb3_mpqdpg.experiments export``; ``--algo ddpg_paper`` the DDPG
baseline's; ``--exp-id K`` an agent kept beside the published one, id 1), runs it from the fixed start
below and writes ``OUT/replay_<trajectory>.png``, in seconds.

Trains ``MPQDPG`` with the hyper-parameters and env options of the zoo config ``--conf`` (by default
``zoo_configs/mpqdpg_tracking.yml``: the paper's hyper-parameters on the tracking formulation, ours;
``--conf zoo_configs/mpqdpg.yml`` for the paper's formulation) (a progress bar on the terminal, TensorBoard
logs under ``OUT/tensorboard``; watch with ``tensorboard --logdir OUT/tensorboard``), saves the
model to ``OUT/mpqdpg_<trajectory>.zip``, then runs the deterministic policy (no noise) for one
episode from the paper's fixed start (eta = [16, -1, pi/3], phi = [1, 0.1, 0] on RT1; the centre of
the paper's start region on RT2), prints its total reward and RMS tracking error and writes
``OUT/demo_<trajectory>.png``: path against reference, tracking error, thrust and rudder over time.

Every ``--select-every`` steps (10 000: ten episodes; 0: never) the deterministic policy also runs from
``--select-starts`` random starts, ``reset(seed=100..)`` (not the fixed start, nor the comparison tables' seeds
0-19), and the best policy by their mean total reward is kept as ``OUT/mpqdpg_<trajectory>_best.zip``
(:class:`sb3_mpqdpg.callbacks.BestTrackingCallback`, as rl_zoo3 keeps ``best_model.zip``); the demo runs it from
the fixed start too, draws it beside the final policy, and returns its summary (with the final policy's total
as ``final_total_reward``).

The default budget (120 000 steps, 120 episodes) takes about 20 minutes on one CPU core with the default config
(150 000 steps, the study's 150 episodes, took 25.2 minutes alone, 102 steps/s; 120 000 took 22.4 minutes with
another training run on the second core for two thirds of it); a shorter budget trains the first steps of a longer
one to the bit, so ``--timesteps 150000`` goes on to the study's budget. The paper trains for 1 500 000 steps
(``--timesteps 1500000``). A run is checkpointed every
``--checkpoint-freq`` steps and a second run with ``--resume`` continues from the last checkpoint.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import torch as th
import yaml

import sb3_mpqdpg  # noqa: F401  (registers the env ids)
from envs.trajectories import FIXED_STARTS
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.callbacks import BestTrackingCallback
from sb3_mpqdpg.common.checkpoint import StepCheckpointCallback
from sb3_mpqdpg.evaluate import save_env_kwargs, saved_env_kwargs
from sb3_mpqdpg.rollout import EpisodeRecord, plot_episodes, run_episode

#: the first seed of the starts that select the best policy (``--select-starts`` of them): not the comparison's 0-19
SELECTION_SEED = 100

DEFAULT_CONF = Path(__file__).resolve().parents[1] / "zoo_configs" / "mpqdpg_tracking.yml"


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--timesteps", type=int, default=120_000, help="training budget in env steps")
    parser.add_argument("--threads", type=int, default=1,
                        help="torch threads (1: with 400-300 nets two threads are only ~13%% faster here, "
                             "and much slower when another process uses the CPU)")  # fmt: skip
    parser.add_argument("--trajectory", choices=sorted(FIXED_STARTS), default="RT1")
    parser.add_argument("--conf", default=str(DEFAULT_CONF),
                        help="zoo config whose hyper-parameters and env_kwargs to train with (default: the tracking formulation's)")  # fmt: skip
    parser.add_argument("--n-actors", type=int, default=None, help="n (default: the config's)")
    parser.add_argument("--n-critics", type=int, default=None, help="m (default: the config's)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="demo_output", help="output folder")
    parser.add_argument("--checkpoint-freq", type=int, default=20_000)
    parser.add_argument("--resume", action="store_true", help="continue from the last checkpoint in OUT")
    parser.add_argument("--select-every", type=int, default=10_000,
                        help="steps between evaluations on --select-starts starts that keep the best policy (0: none)")  # fmt: skip
    parser.add_argument("--select-starts", type=int, default=20, help="random starts of those evaluations (default 20)")
    parser.add_argument("--replay", action="store_true", help="replay the published agent instead of training")
    parser.add_argument("--algo", default="mpqdpg",
                        help="--replay: whose published agent (default mpqdpg; ddpg_paper: the paper-faithful DDPG baseline; "
                             "ddpg, td3: SB3's, on the tracking formulation)")  # fmt: skip
    parser.add_argument("--exp-id", type=int, default=1,
                        help="--replay: the agent's experiment id (default 1, the published one; see trained_agents/README.md)")  # fmt: skip
    parser.add_argument(
        "--agents",
        default=str(Path(__file__).resolve().parents[1] / "trained_agents"),
        help="folder of published agents (for --replay)",
    )
    args = parser.parse_args(argv)
    if args.timesteps < 1:
        parser.error("--timesteps must be >= 1")
    if args.threads < 1:
        parser.error("--threads must be >= 1")
    if args.exp_id < 1:
        parser.error("--exp-id must be >= 1")
    if args.select_every < 0:
        parser.error("--select-every must be >= 0 (0: no selection)")
    if args.select_starts < 1:
        parser.error("--select-starts must be >= 1")
    if not args.replay and not Path(args.conf).exists():
        parser.error(f"--conf: no zoo config {args.conf}")
    return args


def evaluate_and_plot(models: dict[str, Any], env_id: str, trajectory: str, seed: int, figure_path: Path, title: str,
                      env_kwargs: dict | None = None) -> dict[str, EpisodeRecord]:  # fmt: skip
    """One deterministic episode of each of ``models`` (by label) from the trajectory's fixed start: print the
    figures, draw the panels (all in one figure)."""
    records = {}
    for label, model in models.items():
        record = run_episode(model, gym.make(env_id, **(env_kwargs or {})), seed=seed, options=FIXED_STARTS[trajectory])
        print(f"{label}, from the fixed start: total reward {record.total_reward:.1f}, "
              f"RMS tracking error {record.rms_error:.2f} m, max {record.max_error:.2f} m"
              + (" (diverged)" if record.diverged else ""))  # fmt: skip
        records[label] = record
    figure = plot_episodes(records, figure_path, title=title)
    print(f"figure: {figure}")
    return records


def replay(args: argparse.Namespace, out: Path) -> dict[str, float]:
    """Load the published agent for ``args.trajectory`` and run it once from the fixed start."""
    from sb3_mpqdpg.evaluate import load_model
    from sb3_mpqdpg.experiments.export import AGENT_EXP_ID, find_agents

    env_id = f"RemusTracking-{args.trajectory}-v0"
    found = find_agents(args.agents, env_id, exp_id=args.exp_id, algo=args.algo)
    kind = "published" if args.exp_id == AGENT_EXP_ID else "kept"
    if not found:
        raise SystemExit(f"no {kind} {args.algo} agent for {env_id} with experiment id {args.exp_id} under {args.agents} "
                         "(write one with `python -m sb3_mpqdpg.experiments export`)")  # fmt: skip
    path = found[0]
    source = yaml.safe_load((path.parent / "source.yml").read_text()) if (path.parent / "source.yml").exists() else {}
    algo = source.get("algo", path.parents[1].name)
    env_kwargs = saved_env_kwargs(path)  # the run's env_kwargs, as the zoo's enjoy reads them
    model = load_model(f"{algo}:{path}")
    who = "published agent" if kind == "published" else f"agent kept beside the published one, experiment id {args.exp_id}"
    print(f"replaying {path} ({who})" + (f": {source['variant']} of spec {source['spec']!r}, seed {source['seed']}, "
                                  f"after {source['episode']} training episodes" if source else ""))  # fmt: skip
    (record,) = evaluate_and_plot({source.get("variant", algo): model}, env_id, args.trajectory, args.seed,
                                  out / f"replay_{args.trajectory}.png",
                                  f"{env_id}: {who} ({path.parents[1].name}), deterministic policy, fixed start",
                                  env_kwargs).values()  # fmt: skip
    return record.summary()


def main(argv=None) -> dict[str, float]:
    args = parse_args(argv)
    th.set_num_threads(args.threads)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.replay:
        return replay(args, out)
    from sb3_mpqdpg.zoo import config_env_kwargs, load_hyperparams

    env_id = f"RemusTracking-{args.trajectory}-v0"
    env_kwargs = config_env_kwargs(args.conf, env_id)
    env = gym.make(env_id, **env_kwargs)
    overrides = {k: v for k, v in (("n_actors", args.n_actors), ("n_critics", args.n_critics)) if v is not None}
    params = load_hyperparams(args.conf, env_id, env.action_space.shape[0], overrides, env=env)
    checkpoints = out / "checkpoints"
    saved = sorted(checkpoints.glob("mpqdpg_*_steps.zip"), key=lambda p: int(p.stem.split("_")[-2]))
    if args.resume and saved:
        print(f"resuming from {saved[-1]}")
        model = MPQDPG.load(saved[-1], env=env, tensorboard_log=str(out / "tensorboard"))
        buffer = saved[-1].with_name(saved[-1].stem.replace("mpqdpg_", "mpqdpg_replay_buffer_") + ".pkl")
        if buffer.exists():
            model.load_replay_buffer(buffer)
    else:
        print(f"training MPQ-DPG with {args.conf}" + (f", env options {env_kwargs}" if env_kwargs else ""))
        model = MPQDPG("MlpPolicy", env, seed=args.seed, tensorboard_log=str(out / "tensorboard"),
                       verbose=0, **params)  # fmt: skip
    remaining = args.timesteps - model.num_timesteps
    start = time.perf_counter()
    best_path = out / f"mpqdpg_{args.trajectory}_best.zip"
    if not args.resume:  # a new run's selection starts afresh
        best_path.unlink(missing_ok=True)
        best_path.with_suffix(".json").unlink(missing_ok=True)
    if remaining > 0:
        callbacks = [StepCheckpointCallback(args.checkpoint_freq, str(checkpoints), name_prefix="mpqdpg")]
        if args.select_every:
            seeds = range(SELECTION_SEED, SELECTION_SEED + args.select_starts)
            callbacks.append(BestTrackingCallback(args.select_every, seeds, best_path, env_id, env_kwargs))
        model.learn(remaining, callback=callbacks, progress_bar=True, reset_num_timesteps=not args.resume,
                    tb_log_name=f"MPQDPG_{args.trajectory}")  # fmt: skip
    train_s = time.perf_counter() - start
    model_path = out / f"mpqdpg_{args.trajectory}.zip"
    model.save(model_path)
    save_env_kwargs(model_path, env_kwargs)  # its env options where evaluate and the zoo's enjoy look

    print(f"trained {model.num_timesteps} steps in {train_s / 60:.1f} min; model saved to {model_path}")
    name = f"MPQ-DPG n={model.n_actors}, m={model.n_critics}"
    models = {f"{name}, final ({model.num_timesteps} steps)": model}
    best = None
    if best_path.exists():
        best = json.loads(best_path.with_suffix(".json").read_text())
        save_env_kwargs(best_path, env_kwargs)
        print(f"best policy of the evaluations on {len(best['seeds'])} random starts: {best['mean_reward']:.1f} at "
              f"{best['timesteps']} steps, saved to {best_path}")  # fmt: skip
        models[f"{name}, best of the evaluations ({best['timesteps']} steps)"] = MPQDPG.load(best_path, device="cpu")
    records = evaluate_and_plot(models, env_id, args.trajectory, args.seed, out / f"demo_{args.trajectory}.png",
                                f"{env_id} (deterministic policy, fixed start)", env_kwargs)  # fmt: skip
    print(f"TensorBoard: tensorboard --logdir {out / 'tensorboard'}")
    final, *selected = records.values()
    if not selected:
        return final.summary()
    return {**selected[0].summary(), "final_total_reward": final.total_reward, "selected_at": best["timesteps"]}


if __name__ == "__main__":
    main()
