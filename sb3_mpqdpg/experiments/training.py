"""Train one run: to its episodes, checkpointed, evaluated, resumable, stopped at a deadline.

A run given a ``deadline`` (``run --time-limit``: a batch job's wall-time limit) stops at its first checkpoint
past it, writing neither ``model.zip`` nor ``done.json``.

A second ``run`` skips runs with ``done.json`` and resumes the others from their last checkpoint,
dropping CSV rows written after it. A finished run keeps its final checkpoint, so raising the spec's
``episodes`` extends it (a curve that has not flattened yet goes on where it stopped). A resumed run
continues from the checkpoint's model, optimizers, replay buffer, random generators and training env
(``checkpoint/random_state.pkl``), taken after the training step that follows an episode's last
transition, so it writes what an uninterrupted run writes, bit for bit (on the same machine and
library versions; tested). The folder's layout: :mod:`sb3_mpqdpg.experiments.folders`.
"""

from __future__ import annotations

import copy
import csv
import json
import math
import os
import shutil
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from envs.remus_tracking import step_periods
from envs.trajectories import PAPER_FIXED_START
from sb3_mpqdpg.algorithms import algorithm_class
from sb3_mpqdpg.experiments.checkpoints import (
    CHECKPOINT_FILES,
    checkpoint_neighbours,
    load_random_state,
    recover_checkpoint,
    restore_random_state,
    swap_in,
    write_checkpoint,
    write_json,
)
from sb3_mpqdpg.experiments.folders import (
    EPISODE_FIELDS,
    EVAL_FIELDS,
    LIVE_EVAL_FILE,
    REBUILD_FOLDER,
    find_snapshots,
    finished_in,
    read_best_eval,
    read_rows_upto,
    recorded,
    run_lock,
    snapshot_path,
    truncate_csv,
)
from sb3_mpqdpg.experiments.spec import REPO_ROOT, RunConfig


class LivePolicy:
    """A model whose deterministic policy is a weight average (``MPQDPG(actor_averaging=...)``), acting
    with its live actors instead: ``predict(..., deterministic=False)``, which adds no noise."""

    def __init__(self, model: Any):
        self.model = model

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return self.model.predict(observation, state, episode_start, deterministic=False)


def run_env_kwargs(cfg: RunConfig) -> dict[str, Any]:
    """The env options a run trains and is evaluated with: its zoo config's ``env_kwargs``, then the spec's over them."""
    from sb3_mpqdpg.zoo import config_env_kwargs

    return {**config_env_kwargs(cfg.conf, cfg.env_id), **cfg.env_kwargs}


def eval_starts(cfg: RunConfig) -> list[dict | int]:
    """The fixed evaluation starts: with ``eval_seed`` S, ``reset(seed=S + i)`` (the classical
    controllers' starts for S = 0); without, RT1's paper start, then seeded random starts."""
    if cfg.eval_seed is not None:
        return [cfg.eval_seed + i for i in range(cfg.eval_episodes)]
    starts: list[dict | int] = [PAPER_FIXED_START] if cfg.trajectory == "RT1" else []
    seed = 10_000
    while len(starts) < cfg.eval_episodes:
        starts.append(seed)
        seed += 1
    return starts


class RebuildMismatchError(RuntimeError):
    """A run trained again from episode 0 (``rebuild``) wrote a row other than the one kept for that
    episode: it does not reproduce on this machine (another kind of CPU, other library versions), so
    its checkpoint cannot be rebuilt; the kept rows are left as they were, the rebuild in the run's ``rebuild/``."""


def run_one(cfg: RunConfig, out: str | Path, deadline: float | None = None, rebuild: bool = False) -> dict[str, Any]:
    """Train one run to ``cfg.episodes`` episodes, resuming from its checkpoint if there is one
    (:class:`RunLockedError` if another process is training it), and return ``done.json``'s summary.

    ``deadline`` (a :func:`time.time`): the run stops at its first checkpoint at or past it (it
    always trains to one) and returns the summary with ``"stopped": True``, leaving no ``done.json``.

    A run whose checkpoint has its ``state.json`` but not its model and replay buffer (a clone: git
    keeps the rows, not the model) raises :class:`FileNotFoundError`; with ``rebuild`` it is trained
    again from episode 0 instead (:func:`_rebuild`), beside its rows and checked against them.
    """
    folder = cfg.folder(Path(out))
    with run_lock(folder):
        return _train(cfg, folder, deadline, rebuild)


def _summary(cfg: RunConfig, state: dict, timesteps: int, wall_time: float, **extra: Any) -> dict[str, Any]:
    return {"run": recorded(cfg), "episodes": state["episodes"], "timesteps": timesteps, "wall_time": wall_time,
            "resumes": state["resumes"], **extra}  # fmt: skip


def _train(cfg: RunConfig, folder: Path, deadline: float | None = None, rebuild: bool = False) -> dict[str, Any]:  # noqa: C901 (a run's life, top to bottom)
    import gymnasium as gym
    import torch as th
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor

    import sb3_mpqdpg  # noqa: F401  (registers the envs)
    from sb3_mpqdpg.common.denormals import flush_denormals
    from sb3_mpqdpg.common.saving import save_policy_only
    from sb3_mpqdpg.rollout import run_episodes
    from sb3_mpqdpg.zoo import load_hyperparams

    done_file = folder / "done.json"
    if finished_in(folder, cfg.episodes):
        return json.loads(done_file.read_text())
    th.set_num_threads(1)
    ckpt = folder / "checkpoint"
    recover_checkpoint(ckpt)
    state_file = ckpt / "state.json"
    state = (
        json.loads(state_file.read_text())
        if state_file.exists()
        else {"episodes": 0, "wall_time": 0.0, "resumes": 0, "resumed_at": []}
    )
    missing = [name for name in CHECKPOINT_FILES if not (ckpt / name).exists()]
    if state["episodes"] > 0 and missing:  # a clone of the results without the large files: keep its rows
        if rebuild:
            return _rebuild(cfg, folder, state, deadline)
        raise FileNotFoundError(
            f"{cfg.name}: checkpoint/state.json is at episode {state['episodes']} but checkpoint/{' and '.join(missing)} "
            f"is missing (git keeps a run's CSVs, not its model: docs/experiments.md); bring the checkpoint from the "
            f"machine that trained the run, or rebuild it (run --rebuild-checkpoints: trained again from episode 0 "
            f"beside the rows kept, checked against them)"
        )
    shutil.rmtree(folder / REBUILD_FOLDER, ignore_errors=True)  # a rebuild swapped in just before a crash
    done_file.unlink(missing_ok=True)  # the spec may ask for more episodes: go on from the final checkpoint
    truncate_csv(folder / "episodes.csv", EPISODE_FIELDS, state["episodes"])
    truncate_csv(folder / "eval.csv", EVAL_FIELDS, state["episodes"])
    if (folder / LIVE_EVAL_FILE).exists():
        truncate_csv(folder / LIVE_EVAL_FILE, EVAL_FIELDS, state["episodes"])
    for episode, path in find_snapshots(folder):  # taken after the checkpoint: to be taken again
        if episode > state["episodes"]:
            path.unlink()
    write_json(folder / "config.json", recorded(cfg))

    algo = algorithm_class(cfg.algo)
    env_kwargs = run_env_kwargs(cfg)
    resumed = state["episodes"] > 0
    saved = load_random_state(ckpt) if resumed else None
    if saved is not None:  # the training env as it was, reset to the episode the run goes on with
        env = saved["env"]
    else:
        env = Monitor(gym.make(cfg.env_id, **env_kwargs))  # totals in the paper's units ...
        if cfg.reward_scale != 1.0:  # ... whatever the algorithm learns from
            env = gym.wrappers.TransformReward(env, lambda r: cfg.reward_scale * r)
    steps_per_episode = env.unwrapped.decision_steps  # steps of the algorithm (action_repeat)
    if resumed:
        model = algo.load(ckpt / "model.zip", env=env, device="cpu", tensorboard_log=str(folder / "tensorboard"))
        model.load_replay_buffer(ckpt / "replay_buffer.pkl")
        if saved is not None:
            restore_random_state(model, saved)
        else:  # an earlier runner's checkpoint, without random_state.pkl: a fresh episode, reseeded
            model.get_env().seed(cfg.seed + 7919 * state["episodes"])
            model._last_obs = None
        state["resumes"] += 1
        state.setdefault("resumed_at", []).append(state["episodes"])  # where each resume went on
    else:
        n_actions = int(np.prod(env.action_space.shape))
        params = load_hyperparams(cfg.conf, cfg.env_id, n_actions, copy.deepcopy(cfg.hyperparams), env=env)
        model = algo("MlpPolicy", env, seed=cfg.seed, device="cpu", tensorboard_log=str(folder / "tensorboard"), **params)
        if cfg.init_from is not None:  # fine-tuning: a saved model's weights (its optimizers' moments restart)
            model.set_parameters(str(REPO_ROOT / cfg.init_from), exact_match=True, device="cpu")
    # evaluated on the same options, a mixture's disturbances on every start (its still-water episodes are training's)
    eval_kwargs = {key: value for key, value in env_kwargs.items() if key != "disturbance_probability"}
    eval_env = gym.make(cfg.env_id, **eval_kwargs)
    # a generalist's other trajectories, on the same options and starts (eval_<trajectory>.csv)
    other_envs = {t: gym.make(f"RemusTracking-{t}-v0", **eval_kwargs) for t in cfg.eval_trajectories}
    starts = eval_starts(cfg)
    best_file = folder / "best_eval.npz"

    class Recorder(BaseCallback):
        stopped = False  # checkpointed past the deadline (set at the checkpoint)
        checkpoint_due = False  # an episode to checkpoint has ended: at the next rollout's start

        def _on_training_start(self) -> None:
            self.started = time.perf_counter() - state["wall_time"]
            # critic_warmup: the actor's weights held (no gradient) until this many env steps
            self.warmup_until = self.model.learning_starts + cfg.critic_warmup if cfg.critic_warmup else 0
            self.actor_held = False
            self._hold_actor()
            self.errors: list[float] = []
            self.paper_total = 0.0  # the episode's eq. (15) total, whatever the algorithm learns from
            best = read_best_eval(folder)
            self.best = -math.inf if best is None else float(best["eval_reward"])
            self.finished: int | None = None

        def _hold_actor(self) -> None:
            held = self.num_timesteps < self.warmup_until
            if held != self.actor_held:
                self.model.actor.requires_grad_(not held)
                self.actor_held = held

        def _on_step(self) -> bool:
            if self.stopped:  # before this step's transition is stored: the checkpoint holds the run as it is
                return False
            if self.warmup_until:
                self._hold_actor()
            info = self.locals["infos"][0]
            if "tracking_error_norm" in info:
                self.errors += [period["tracking_error_norm"] for period in step_periods(info)]
                self.paper_total += info["paper_reward"]
            if not self.locals["dones"][0]:
                return True
            state["episodes"] += 1
            episode = state["episodes"]
            wall = time.perf_counter() - self.started
            with open(folder / "episodes.csv", "a", newline="") as f:
                csv.writer(f).writerow([episode, self.num_timesteps, round(self.paper_total, 6),  # as Monitor rounds
                                        float(np.sqrt(np.mean(np.square(self.errors)))), round(wall, 2)])  # fmt: skip
            self.errors, self.paper_total = [], 0.0
            self.finished = episode  # evaluated and checkpointed at the end of this rollout
            return True

        def _on_rollout_end(self) -> None:
            # SB3 calls on_step before it stores the step's transition; at the rollout's end the
            # episode's last transition is in the replay buffer, so the checkpoint misses nothing
            episode, self.finished = self.finished, None
            if episode is None:
                return
            if episode % cfg.eval_every == 0 or episode == cfg.episodes:
                self._evaluate(episode)
            if cfg.snapshot_every and episode % cfg.snapshot_every == 0:
                path = snapshot_path(folder, episode)
                path.parent.mkdir(exist_ok=True)
                save_policy_only(self.model, path)
            # the last too, after learn() (a run can be extended)
            self.checkpoint_due = episode % cfg.checkpoint_every == 0 and episode < cfg.episodes

        def _on_rollout_start(self) -> None:
            # after the training step that follows the episode's last transition, before the next step
            if self.checkpoint_due:
                self.checkpoint_due = False
                self.checkpoint()
                self.stopped = deadline is not None and time.time() >= deadline

        def checkpoint(self) -> None:
            state["wall_time"] = time.perf_counter() - self.started
            write_checkpoint(self.model, state, ckpt)
            self.checkpointed_timesteps = self.num_timesteps

        def _evaluate_into(self, name: str, policy, episode: int, env=eval_env) -> list:
            """``policy`` from every start; its mean total reward and RMS error appended to ``name``."""
            records = run_episodes(policy, env, [(s, None) if isinstance(s, int) else (0, s) for s in starts])
            new = not (folder / name).exists()
            with open(folder / name, "a", newline="") as f:
                if new:
                    csv.writer(f).writerow(EVAL_FIELDS)
                csv.writer(f).writerow([episode, self.num_timesteps, float(np.mean([r.total_reward for r in records])),
                                        float(np.mean([r.rms_error for r in records]))])  # fmt: skip
            return records

        def _evaluate(self, episode: int) -> None:
            if getattr(self.model, "actor_averaging", None) is not None:  # the live actors too, on the same starts
                self._evaluate_into(LIVE_EVAL_FILE, LivePolicy(self.model), episode)
            for trajectory, env in other_envs.items():
                self._evaluate_into(f"eval_{trajectory}.csv", self.model, episode, env)
            records = self._evaluate_into("eval.csv", self.model, episode)
            reward = float(np.mean([r.total_reward for r in records]))
            self.logger.record("experiment/eval_reward", reward)
            if reward > self.best:
                self.best = reward
                first = records[0]
                self.model.save(folder / "best_model.zip")
                np.savez(
                    best_file, eval_reward=reward, episode=episode, state=first.state, reference=first.reference, t=first.t
                )

    remaining = cfg.episodes * steps_per_episode - model.num_timesteps
    recorder = Recorder()
    with flush_denormals(True):
        if remaining > 0:
            model.learn(remaining, callback=recorder, reset_num_timesteps=not resumed, tb_log_name="run", log_interval=10)
    if recorder.stopped:
        return _summary(cfg, state, recorder.checkpointed_timesteps, state["wall_time"], stopped=True)
    if remaining > 0:
        recorder.checkpoint()  # the last episode's
    # the final model is the last checkpoint's (written just above, or the one this run resumed from with
    # nothing left to train): copied, not serialised a second time
    shutil.copyfile(ckpt / "model.zip", folder / "model.zip")
    with open(folder / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    summary = _summary(cfg, state, model.num_timesteps, float(rows[-1]["wall_time"]) if rows else 0.0)
    write_json(done_file, summary)
    return summary


def _rebuild(cfg: RunConfig, folder: Path, kept: dict, deadline: float | None) -> dict[str, Any]:
    """Rebuild the checkpoint a clone lacks (git keeps ``state.json``, not the model and replay
    buffer) by training the run again from episode 0 up to that checkpoint's episode, in
    ``folder/rebuild/`` (a run of its own: checkpointed, stopped at ``deadline``, resumed by the next
    ``run``). A run writes the same rows whenever it is run, resumed or not (bit for bit on the same
    kind of machine and library versions), so every row it writes again is checked against the row kept for that episode
    (all but the wall time), at each stop: a difference raises :class:`RebuildMismatchError`, naming it.
    Once it is at the kept checkpoint's episode, its checkpoint (with the kept ``state.json``'s wall
    time and resumes, and ``rebuilt``: the rebuild's own wall time) replaces the kept one, its policy
    snapshots and ``best_model.zip`` (where it is the kept best evaluation's) fill in those the clone
    lacks, ``rebuild/`` goes, and the run goes on from there as if its checkpoint had been there."""
    shadow = folder / REBUILD_FOLDER
    target = kept["episodes"]
    shadow.mkdir(exist_ok=True)
    again = _train(replace(cfg, episodes=target), shadow, deadline)
    _check_rebuilt(cfg, folder, shadow, again["episodes"], target)
    if again.get("stopped"):
        return {**again, "run": recorded(cfg), "rebuilding": target}
    ckpt, rebuilt = folder / "checkpoint", shadow / "checkpoint"
    new, _ = checkpoint_neighbours(ckpt)
    shutil.rmtree(new, ignore_errors=True)
    shutil.copytree(rebuilt, new)
    own = json.loads((rebuilt / "state.json").read_text())
    write_json(new / "state.json", {**kept, "rebuilt": {"episodes": target, "wall_time": own["wall_time"]}})
    swap_in(ckpt)
    for episode, path in find_snapshots(shadow):
        if not (dest := snapshot_path(folder, episode)).exists():
            dest.parent.mkdir(exist_ok=True)
            os.replace(path, dest)
    best, best_again = read_best_eval(folder), read_best_eval(shadow)
    if best is not None and best_again is not None and int(best["episode"]) == int(best_again["episode"]) \
            and not (folder / "best_model.zip").exists():  # fmt: skip
        os.replace(shadow / "best_model.zip", folder / "best_model.zip")
    shutil.rmtree(shadow)
    return _train(cfg, folder, deadline)


def _check_rebuilt(cfg: RunConfig, folder: Path, shadow: Path, upto: int, target: int) -> None:
    """Every row the rebuild wrote up to episode ``upto`` is the row kept for that episode (the
    rebuild's evaluation at ``target``, its last episode, may be one the kept run did not make)."""
    for name in ("episodes.csv", "eval.csv"):
        kept, again = ({int(r["episode"]): r for r in read_rows_upto(f / name, upto)} for f in (folder, shadow))
        if name == "eval.csv" and target not in kept:
            again.pop(target, None)
        for episode in sorted(set(kept) | set(again)):
            a, b = ({k: v for k, v in r.items() if k != "wall_time"} if r else None
                    for r in (kept.get(episode), again.get(episode)))  # fmt: skip
            if a != b:
                raise RebuildMismatchError(
                    f"{cfg.name}: trained again from episode 0 to rebuild its checkpoint, it wrote {b} for episode "
                    f"{episode} of {name} where the row kept reads {a}: the run does not reproduce on this machine "
                    f"(another kind of CPU, other library versions), so its checkpoint cannot be rebuilt; the kept "
                    f"rows are as they were, the rebuild in {shadow}"
                )
