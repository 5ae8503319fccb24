"""Run an experiment spec: every run on Ray, each checkpointed and resumable.

Each run writes into its folder ``OUT/<trajectory>/<variant>/seed_<k>/``:

- ``episodes.csv``: episode, timesteps, total_reward, rms_error, wall_time (s since the run began,
  summed over resumes), one row per finished training episode (with exploration noise);
- ``eval.csv``: every ``eval_every`` episodes, the deterministic policy (no noise) from
  ``eval_episodes`` fixed starts (RT1: the paper's fixed start first): mean total reward and RMS error;
- ``checkpoint/``: model, replay buffer, ``random_state.pkl`` and ``state.json``, every ``checkpoint_every``
  episodes and at the last; written whole into ``checkpoint.new/`` and swapped in by renames, so a
  crash while it is written leaves the previous checkpoint (or the new one, complete), never a mix;
- ``best_eval.npz``: the best evaluation episode's path (for the trajectory figure), and
  ``best_model.zip``: the model (no replay buffer) as it was at that evaluation;
- ``snapshots/episode_<k>.zip``: every ``snapshot_every`` episodes (0: never), the policy as it was
  (weights only, no optimizer moments), kept for reading the policy over training
  (``python -m sb3_mpqdpg.diagnostics --snapshots OUT/<trajectory>/<variant>/seed_<k>``); those taken
  after the checkpoint a run resumes from are deleted and taken again;
- ``tensorboard/``, ``model.zip`` and ``done.json`` at the end;
- ``error.log``: the traceback, where the run raised an exception (the spec's other runs go on;
  ``run_spec`` raises :class:`RunsFailedError` at the end); deleted when the run next finishes;
- ``rebuild/``: while a run whose checkpoint a clone lacks is trained again from episode 0 to
  rebuild it (``run --rebuild-checkpoints``), that run, checked against the rows kept (:func:`_rebuild`);
- ``run.lock``: held (``flock``) by the process training the run, so that a second ``run`` of the
  spec started beside the first (another shell, another ``--only``) skips the run instead of
  writing into it too. The lock goes with its process, so a killed run leaves none behind; where
  ``fcntl`` is missing (Windows) or the filesystem ignores ``flock`` (some network mounts), runs
  are not locked.

A run given a ``deadline`` (``run --time-limit``: a batch job's wall-time limit)
stops at its first checkpoint past it, writing neither ``model.zip`` nor ``done.json``, and the spec's
runs not started by then are left for the next ``run``.

A second ``run`` skips runs with ``done.json`` and resumes the others from their last checkpoint,
dropping CSV rows written after it. A finished run keeps its final checkpoint, so raising the spec's
``episodes`` extends it (a curve that has not flattened yet goes on where it stopped). A resumed run
continues from the checkpoint's model, optimizers, replay buffer, random generators and training env
(``checkpoint/random_state.pkl``), taken after the training step that follows an episode's last
transition, so it writes what an uninterrupted run writes, bit for bit (on the same machine and
library versions; tested). A checkpoint without ``random_state.pkl`` (an earlier runner's)
resumes with a fresh episode and generators reseeded from the episode number instead.
"""

from __future__ import annotations

import contextlib
import copy
import csv
import fnmatch
import json
import math
import os
import shutil
import sys
import threading
import time
import traceback
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np

from envs.trajectories import PAPER_FIXED_START
from sb3_mpqdpg.algorithms import algorithm_class
from sb3_mpqdpg.experiments.spec import REPO_ROOT, RunConfig, Spec

EPISODE_FIELDS = ["episode", "timesteps", "total_reward", "rms_error", "wall_time"]
EVAL_FIELDS = ["episode", "timesteps", "eval_reward", "eval_rms_error"]
#: with ``actor_averaging``, the live actors' evaluations beside eval.csv's (the weight average's), same starts
LIVE_EVAL_FILE = "eval_live.csv"
REBUILD_FOLDER = "rebuild"  # a run trained again from episode 0 to rebuild its checkpoint (run_one's rebuild)
CHECKPOINT_FILES = ("model.zip", "replay_buffer.pkl")  # what checkpoint/ holds beside state.json ...
RANDOM_STATE_FILE = "random_state.pkl"  # ... and this (none in an earlier runner's checkpoints)


def _save_random_state(model, ckpt: Path) -> None:
    """Write what a resumed run needs, beside the model and the replay buffer, to go on exactly as an
    uninterrupted one: the global generators (numpy: the replay buffer's samples, the OU noise,
    MPQ-DPG's draws; torch; python), the action space's (the warm-up actions), and the training env
    itself (its generator, and the episode the vector env has already reset it to, with that
    episode's first observation)."""
    import random

    import cloudpickle
    import torch as th

    saved = {"numpy": np.random.get_state(), "torch": th.get_rng_state(), "python": random.getstate(),
             "action_space": model.action_space.np_random.bit_generator.state, "env": model.get_env().envs[0],
             "last_obs": model._last_obs, "last_episode_starts": model._last_episode_starts}  # fmt: skip
    (ckpt / RANDOM_STATE_FILE).write_bytes(cloudpickle.dumps(saved))


def _load_random_state(ckpt: Path) -> dict[str, Any] | None:
    import cloudpickle

    path = ckpt / RANDOM_STATE_FILE
    return cloudpickle.loads(path.read_bytes()) if path.exists() else None


def _restore_random_state(model, saved: dict[str, Any]) -> None:
    """After ``load`` (which reseeds everything with the run's seed): the generators as they were."""
    import random

    import torch as th

    np.random.set_state(saved["numpy"])
    th.set_rng_state(saved["torch"])
    random.setstate(saved["python"])
    model.action_space.np_random.bit_generator.state = saved["action_space"]
    model._last_obs, model._last_episode_starts = saved["last_obs"], saved["last_episode_starts"]


def _beside(ckpt: Path) -> tuple[Path, Path]:
    """``checkpoint.new/`` (a checkpoint being written) and ``checkpoint.old/`` (the one it replaces)."""
    return ckpt.with_name(ckpt.name + ".new"), ckpt.with_name(ckpt.name + ".old")


def _recover_checkpoint(ckpt: Path) -> None:
    """Finish or undo a checkpoint that a crash interrupted (see :func:`_write_checkpoint`): a complete
    ``checkpoint.new/`` (its ``state.json`` is written last) left where ``checkpoint/`` was moved
    aside becomes the checkpoint, else the one moved aside goes back; what is left over goes."""
    new, old = _beside(ckpt)
    if not ckpt.exists():
        if (new / "state.json").exists():
            os.replace(new, ckpt)
        elif old.exists():
            os.replace(old, ckpt)
    for leftover in (new, old):
        shutil.rmtree(leftover, ignore_errors=True)


def _write_checkpoint(model, state: dict, ckpt: Path) -> None:
    """Write the checkpoint whole into ``checkpoint.new/`` (``state.json`` last), then put it in the
    place of ``ckpt``: ``ckpt`` is moved aside, the new one renamed to it, the old one removed. Each
    step is a rename, so a crash at any point leaves a whole checkpoint (the old or the new) for
    :func:`_recover_checkpoint`, never a newer model beside an older ``state.json``."""
    new, old = _beside(ckpt)
    for leftover in (new, old):
        shutil.rmtree(leftover, ignore_errors=True)
    new.mkdir()
    model.save(new / "model.zip")
    model.save_replay_buffer(new / "replay_buffer.pkl")
    _save_random_state(model, new)
    _write_json(new / "state.json", state)
    _swap_in(ckpt)


def _swap_in(ckpt: Path) -> None:
    """Put the whole ``checkpoint.new/`` (its ``state.json`` written last) in the place of ``ckpt``."""
    new, old = _beside(ckpt)
    if ckpt.exists():
        os.replace(ckpt, old)
    os.replace(new, ckpt)
    shutil.rmtree(old, ignore_errors=True)


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``path`` through a temporary file renamed over it: a crash leaves the old text or the new."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _write_json(path: Path, data: dict) -> None:
    write_text_atomic(path, json.dumps(data, indent=1))


def _recorded(cfg: RunConfig) -> dict:
    """The run's config as ``config.json`` keeps it: a zoo config inside the repository by its
    repository-relative path, so that every clone (and a run resumed in one) writes the same file."""
    data = asdict(cfg)
    conf = Path(cfg.conf)
    if conf.is_relative_to(REPO_ROOT):
        data["conf"] = conf.relative_to(REPO_ROOT).as_posix()
    return data


def recorded_config(folder: str | Path) -> RunConfig:
    """The :class:`RunConfig` a run's ``config.json`` keeps (:func:`_recorded`'s inverse: a repository-relative
    zoo config made absolute again)."""
    recorded = json.loads((Path(folder) / "config.json").read_text())
    cfg = RunConfig(**{k: v for k, v in recorded.items() if k in RunConfig.__dataclass_fields__})
    return replace(cfg, conf=str(Path(cfg.conf) if Path(cfg.conf).is_absolute() else REPO_ROOT / cfg.conf))


def _truncate_csv(path: Path, fields: list[str], last_episode: int) -> None:
    """Keep the header and the rows up to ``last_episode`` (those covered by the checkpoint)."""
    rows = read_rows_upto(path, last_episode)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)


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


class RunLockedError(RuntimeError):
    """The run is being trained by another process (its ``run.lock`` is held)."""


class RebuildMismatchError(RuntimeError):
    """A run trained again from episode 0 (``rebuild``) wrote a row other than the one kept for that
    episode: it does not reproduce on this machine (another kind of CPU, other library versions), so
    its checkpoint cannot be rebuilt; the kept rows are left as they were, the rebuild in the run's ``rebuild/``."""


class RunsFailedError(RuntimeError):
    """Raised by :func:`run_spec` after the spec's other runs went on: some runs raised an exception.

    ``failures`` maps each failed run's name to its error's one-line description (the traceback is
    in the run's ``error.log``); ``results`` holds the finished runs' summaries, as ``run_spec``
    would have returned them."""

    def __init__(self, failures: dict[str, str], results: list[dict[str, Any]]):
        self.failures = failures
        self.results = results
        names = ", ".join(failures)
        super().__init__(f"{len(failures)} run(s) failed: {names} (tracebacks in each run's error.log)")


@contextlib.contextmanager
def run_lock(folder: Path):
    """Hold ``folder/run.lock`` for the block, or raise :class:`RunLockedError` naming the holder's pid."""
    try:
        import fcntl
    except ImportError:  # Windows: runs are not locked
        yield
        return
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / "run.lock", "a+") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.seek(0)
            holder = f.read().strip() or "?"
            raise RunLockedError(f"{folder} is being run by another process (pid {holder})") from None
        f.seek(0)
        f.truncate()
        f.write(str(os.getpid()))
        f.flush()
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def snapshot_path(folder: Path, episode: int) -> Path:
    """Where the runner keeps a run's policy snapshot of ``episode``."""
    return Path(folder) / "snapshots" / f"episode_{episode:05d}.zip"


def find_snapshots(folder: str | Path) -> list[tuple[int, Path]]:
    """A run's policy snapshots as ``(episode, path)``, by episode."""
    found = [(int(p.stem.rpartition("_")[2]), p) for p in (Path(folder) / "snapshots").glob("episode_*.zip")]
    return sorted(found)


def read_best_eval(folder: str | Path) -> dict[str, np.ndarray] | None:
    """A run's ``best_eval.npz`` (its best deterministic evaluation so far: ``eval_reward``, ``episode``
    and the first start's ``state``, ``reference``, ``t``), None before its first evaluation."""
    path = Path(folder) / "best_eval.npz"
    if not path.exists():
        return None
    with np.load(path) as data:
        return dict(data)


def best_evaluated(cfgs: list[RunConfig], out: str | Path) -> tuple[RunConfig, dict[str, np.ndarray]] | None:
    """Of ``cfgs`` (the seeds of a variant, say), the run whose best evaluation scored highest (the
    first of equals), with its :func:`read_best_eval`; None where none has been evaluated yet."""
    found = [(cfg, best) for cfg in cfgs if (best := read_best_eval(cfg.folder(Path(out)))) is not None]
    return max(found, key=lambda item: float(item[1]["eval_reward"]), default=None)


def is_finished(cfg: RunConfig, out: str | Path) -> bool:
    """Has the run written ``done.json`` for ``cfg.episodes`` (or more, or with no checkpoint to extend)?"""
    return _finished_in(cfg.folder(Path(out)), cfg.episodes)


def _finished_in(folder: Path, episodes: int) -> bool:
    if not (folder / "done.json").exists():
        return False
    done = json.loads((folder / "done.json").read_text())["episodes"]
    return done >= episodes or not (folder / "checkpoint" / "state.json").exists()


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
    return {"run": _recorded(cfg), "episodes": state["episodes"], "timesteps": timesteps, "wall_time": wall_time,
            "resumes": state["resumes"], **extra}  # fmt: skip


def _train(cfg: RunConfig, folder: Path, deadline: float | None = None, rebuild: bool = False) -> dict[str, Any]:  # noqa: C901 (a run's life, top to bottom)
    import gymnasium as gym
    import torch as th
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor

    import sb3_mpqdpg  # noqa: F401  (registers the envs)
    from sb3_mpqdpg.common.denormals import flush_denormals
    from sb3_mpqdpg.common.saving import save_policy_only
    from sb3_mpqdpg.evaluation import run_episodes
    from sb3_mpqdpg.zoo import load_hyperparams

    done_file = folder / "done.json"
    if _finished_in(folder, cfg.episodes):
        return json.loads(done_file.read_text())
    th.set_num_threads(1)
    ckpt = folder / "checkpoint"
    _recover_checkpoint(ckpt)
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
    _truncate_csv(folder / "episodes.csv", EPISODE_FIELDS, state["episodes"])
    _truncate_csv(folder / "eval.csv", EVAL_FIELDS, state["episodes"])
    if (folder / LIVE_EVAL_FILE).exists():
        _truncate_csv(folder / LIVE_EVAL_FILE, EVAL_FIELDS, state["episodes"])
    for episode, path in find_snapshots(folder):  # taken after the checkpoint: to be taken again
        if episode > state["episodes"]:
            path.unlink()
    _write_json(folder / "config.json", _recorded(cfg))

    algo = algorithm_class(cfg.algo)
    env_kwargs = run_env_kwargs(cfg)
    resumed = state["episodes"] > 0
    saved = _load_random_state(ckpt) if resumed else None
    if saved is not None:  # the training env as it was, reset to the episode the run goes on with
        env = saved["env"]
    else:
        env = Monitor(gym.make(cfg.env_id, **env_kwargs))  # totals in the paper's units ...
        if cfg.reward_scale != 1.0:  # ... whatever the algorithm learns from
            env = gym.wrappers.TransformReward(env, lambda r: cfg.reward_scale * r)
    steps_per_episode = env.unwrapped.episode_steps
    if resumed:
        model = algo.load(ckpt / "model.zip", env=env, device="cpu", tensorboard_log=str(folder / "tensorboard"))
        model.load_replay_buffer(ckpt / "replay_buffer.pkl")
        if saved is not None:
            _restore_random_state(model, saved)
        else:  # an earlier runner's checkpoint, without random_state.pkl: a fresh episode, reseeded
            model.get_env().seed(cfg.seed + 7919 * state["episodes"])
            model._last_obs = None
        state["resumes"] += 1
        state.setdefault("resumed_at", []).append(state["episodes"])  # where each resume went on
    else:
        n_actions = int(np.prod(env.action_space.shape))
        params = load_hyperparams(cfg.conf, cfg.env_id, n_actions, copy.deepcopy(cfg.hyperparams))
        model = algo("MlpPolicy", env, seed=cfg.seed, device="cpu", tensorboard_log=str(folder / "tensorboard"), **params)
    eval_env = gym.make(cfg.env_id, **env_kwargs)
    # a generalist's other trajectories, on the same options and starts (eval_<trajectory>.csv)
    other_envs = {t: gym.make(f"RemusTracking-{t}-v0", **env_kwargs) for t in cfg.eval_trajectories}
    starts = eval_starts(cfg)
    best_file = folder / "best_eval.npz"

    class Recorder(BaseCallback):
        stopped = False  # checkpointed past the deadline (set at the checkpoint)
        checkpoint_due = False  # an episode to checkpoint has ended: at the next rollout's start

        def _on_training_start(self) -> None:
            self.started = time.perf_counter() - state["wall_time"]
            self.errors: list[float] = []
            self.paper_total = 0.0  # the episode's eq. (15) total, whatever the algorithm learns from
            best = read_best_eval(folder)
            self.best = -math.inf if best is None else float(best["eval_reward"])
            self.finished: int | None = None

        def _on_step(self) -> bool:
            if self.stopped:  # before this step's transition is stored: the checkpoint holds the run as it is
                return False
            info = self.locals["infos"][0]
            if "tracking_error_norm" in info:
                self.errors.append(info["tracking_error_norm"])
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
            _write_checkpoint(self.model, state, ckpt)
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
    _write_json(done_file, summary)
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
        return {**again, "run": _recorded(cfg), "rebuilding": target}
    ckpt, rebuilt = folder / "checkpoint", shadow / "checkpoint"
    new, _ = _beside(ckpt)
    shutil.rmtree(new, ignore_errors=True)
    shutil.copytree(rebuilt, new)
    own = json.loads((rebuilt / "state.json").read_text())
    _write_json(new / "state.json", {**kept, "rebuilt": {"episodes": target, "wall_time": own["wall_time"]}})
    _swap_in(ckpt)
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


def read_rows_upto(path: Path, last_episode: int) -> list[dict[str, str]]:
    """A run's CSV rows (``episodes.csv`` or ``eval.csv``) up to ``last_episode``; none where it is missing."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if int(r["episode"]) <= last_episode]


def _run_unless_late(cfg: RunConfig, out: str | Path, deadline: float | None, rebuild: bool = False) -> dict[str, Any] | None:
    """:func:`run_one`, or ``None`` without starting where ``deadline`` has passed (a run queued on Ray)."""
    if deadline is not None and time.time() >= deadline:
        return None
    return run_one(cfg, out, deadline, rebuild)


def episodes_written(runs: list[RunConfig], out: Path) -> int:
    """Training episodes the runs' CSVs hold so far (for the progress display)."""
    count = 0
    for cfg in runs:
        path = cfg.folder(out) / "episodes.csv"
        if path.exists():
            with open(path, newline="") as f:
                count += max(0, sum(1 for _ in f) - 1)
    return count


def select_runs(spec: Spec, only: list[str] | None = None) -> list[RunConfig]:
    """The spec's runs, or those whose name matches one of the shell patterns ``only``, in the
    patterns' order (a queue: the first pattern's runs first), the spec's order within a pattern."""
    runs = spec.runs()
    if not only:
        return runs
    chosen = []
    for pattern in only:
        chosen += [r for r in runs if fnmatch.fnmatchcase(r.name, pattern) and r not in chosen]
    if not chosen:
        raise ValueError(f"only={only!r} matches none of the runs of {spec.name!r} (e.g. {runs[0].name!r})")
    return chosen


def run_spec(spec: Spec, out: str | Path, address: str | None = None, num_cpus: int | None = None,  # noqa: C901 (one pass over the spec's runs)
             executor: str = "ray", only: list[str] | None = None, time_limit: float | None = None,
             rebuild: bool = False) -> list[dict[str, Any]]:  # fmt: skip
    """Run every run of ``spec`` not finished yet: on Ray (local by default, ``address`` for a cluster)
    or one after the other in this process (``executor="serial"``), and return the finished runs'
    summaries. A progress bar shows runs done and running, and the training episodes written out of
    the selected runs' episodes. ``only`` (shell patterns such as ``"RT2/*/seed_0"``) runs a part of the
    spec, started (on Ray: submitted) in the patterns' order; the report always covers the whole
    spec. Runs another process is training (``run.lock`` held) are skipped with a message and left
    out of the results. ``time_limit`` (seconds from now): runs still training then stop at their
    next checkpoint, runs not started by then do not start (each is named in a message); a later
    ``run`` goes on with them. A run that raises an exception does not stop the others: its
    traceback goes to its ``error.log`` and a message, and once every other run has ended
    :class:`RunsFailedError` names the failed runs (a later ``run`` resumes them from their last
    checkpoint, once the cause is mended). ``rebuild``: runs whose checkpoint lacks its model and
    replay buffer (a clone of the results) are trained again from episode 0 to rebuild it, checked
    row by row against the rows kept, instead of failing (:func:`run_one`)."""
    from tqdm import tqdm

    if time_limit is not None and not (isinstance(time_limit, (int, float)) and time_limit >= 0):
        raise ValueError(f"time_limit must be a number of seconds >= 0, got {time_limit!r}")
    deadline = None if time_limit is None else time.time() + time_limit
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs = select_runs(spec, only)
    todo = [r for r in runs if not is_finished(r, out)]
    results = [json.loads((r.folder(out) / "done.json").read_text()) for r in runs if r not in todo]
    bar = tqdm(total=len(runs), initial=len(results), unit="run", desc=f"{spec.name}")

    def skip(cfg: RunConfig, error: RunLockedError) -> None:
        error = getattr(error, "cause", error)  # Ray's RayTaskError(RunLockedError) holds the task's own
        bar.write(f"skipped {cfg.name}: {error}", file=sys.stderr)
        bar.update(1)

    failures: dict[str, str] = {}

    def fail(cfg: RunConfig, error: BaseException) -> None:
        cause = getattr(error, "cause", None) or error  # Ray's RayTaskError holds the task's own ...
        text = str(error) if cause is not error else "".join(traceback.format_exception(error))  # ... and its traceback
        folder = cfg.folder(out)
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "error.log").write_text(text)
        failures[cfg.name] = f"{type(cause).__name__}: {cause}".splitlines()[0]
        bar.write(f"failed {cfg.name}: {failures[cfg.name]} (traceback in {folder / 'error.log'}); "
                  "the other runs go on", file=sys.stderr)  # fmt: skip
        bar.update(1)

    def collect(cfg: RunConfig, result: dict[str, Any] | None) -> None:
        if result is None:
            bar.write(f"not started {cfg.name}: the time limit has passed", file=sys.stderr)
        elif result.get("stopped"):
            rebuilding = f" (rebuilding its checkpoint of episode {result['rebuilding']})" if "rebuilding" in result else ""
            bar.write(f"stopped {cfg.name} at its checkpoint of episode {result['episodes']}{rebuilding} (time limit); "
                      "a later run resumes it", file=sys.stderr)  # fmt: skip
        else:
            (cfg.folder(out) / "error.log").unlink(missing_ok=True)
            results.append(result)
            bar.update(1)

    def finish() -> list[dict[str, Any]]:
        bar.close()
        if failures:
            raise RunsFailedError(failures, results)
        return results

    total_episodes = sum(cfg.episodes for cfg in runs)

    def show(running: str | int) -> None:
        bar.set_postfix(running=running, episodes=f"{episodes_written(runs, out)}/{total_episodes}")

    def tick(stop: threading.Event, name: str) -> None:
        while not stop.wait(5.0):
            show(name)

    if executor == "serial":
        for cfg in todo:
            if deadline is not None and time.time() >= deadline:  # not started: not shown as running
                collect(cfg, None)
                continue
            show(cfg.name)
            stop = threading.Event()  # the run trains in this thread: another one keeps the display moving
            ticker = threading.Thread(target=tick, args=(stop, cfg.name), daemon=True)
            ticker.start()
            try:
                collect(cfg, run_one(cfg, out, deadline, rebuild))  # not late: checked above
            except RunLockedError as error:
                skip(cfg, error)
            except Exception as error:  # one run's failure does not end the queue
                fail(cfg, error)
            finally:
                stop.set()
                ticker.join()
        show("none")
        return finish()
    if executor != "ray":
        raise ValueError(f"executor must be 'ray' or 'serial', got {executor!r}")
    import ray

    if not ray.is_initialized():
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=num_cpus or os.cpu_count(), include_dashboard=False, log_to_driver=False)
    remote = ray.remote(num_cpus=1, max_retries=0)(_run_unless_late)
    pending = {remote.remote(cfg, str(out.resolve()), deadline, rebuild): cfg for cfg in todo}
    while pending:
        show(len(pending))
        ready, _ = ray.wait(list(pending), num_returns=1, timeout=5.0)
        for ref in ready:
            cfg = pending.pop(ref)
            try:
                collect(cfg, ray.get(ref))
            except RunLockedError as error:  # Ray re-raises a task's exception as a subclass of its type
                skip(cfg, error)
            except Exception as error:
                fail(cfg, error)
    show(0)
    return finish()
