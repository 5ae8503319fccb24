"""A run's folder: what the runner writes there, and the readers report, goal, export and diagnostics use.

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
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from sb3_mpqdpg.experiments.spec import REPO_ROOT, RunConfig

EPISODE_FIELDS = ["episode", "timesteps", "total_reward", "rms_error", "wall_time"]
EVAL_FIELDS = ["episode", "timesteps", "eval_reward", "eval_rms_error"]
#: with ``actor_averaging``, the live actors' evaluations beside eval.csv's (the weight average's), same starts
LIVE_EVAL_FILE = "eval_live.csv"
REBUILD_FOLDER = "rebuild"  # a run trained again from episode 0 to rebuild its checkpoint (run_one's rebuild)


def recorded(cfg: RunConfig) -> dict:
    """The run's config as ``config.json`` keeps it: a zoo config inside the repository by its
    repository-relative path, so that every clone (and a run resumed in one) writes the same file."""
    data = asdict(cfg)
    if data["init_from"] is None:  # as runs recorded it before the option existed
        del data["init_from"]
    if not data["critic_warmup"]:
        del data["critic_warmup"]
    conf = Path(cfg.conf)
    if conf.is_relative_to(REPO_ROOT):
        data["conf"] = conf.relative_to(REPO_ROOT).as_posix()
    return data


def recorded_config(folder: str | Path) -> RunConfig:
    """The :class:`RunConfig` a run's ``config.json`` keeps (:func:`recorded`'s inverse: a repository-relative
    zoo config made absolute again)."""
    recorded = json.loads((Path(folder) / "config.json").read_text())
    cfg = RunConfig(**{k: v for k, v in recorded.items() if k in RunConfig.__dataclass_fields__})
    return replace(cfg, conf=str(Path(cfg.conf) if Path(cfg.conf).is_absolute() else REPO_ROOT / cfg.conf))


def truncate_csv(path: Path, fields: list[str], last_episode: int) -> None:
    """Keep the header and the rows up to ``last_episode`` (those covered by the checkpoint)."""
    rows = read_rows_upto(path, last_episode)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)


class RunLockedError(RuntimeError):
    """The run is being trained by another process (its ``run.lock`` is held)."""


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
    return finished_in(cfg.folder(Path(out)), cfg.episodes)


def finished_in(folder: Path, episodes: int) -> bool:
    if not (folder / "done.json").exists():
        return False
    done = json.loads((folder / "done.json").read_text())["episodes"]
    return done >= episodes or not (folder / "checkpoint" / "state.json").exists()


def read_rows_upto(path: Path, last_episode: int) -> list[dict[str, str]]:
    """A run's CSV rows (``episodes.csv`` or ``eval.csv``) up to ``last_episode``; none where it is missing."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if int(r["episode"]) <= last_episode]


def episodes_written(runs: list[RunConfig], out: Path) -> int:
    """Training episodes the runs' CSVs hold so far (for the progress display)."""
    count = 0
    for cfg in runs:
        path = cfg.folder(out) / "episodes.csv"
        if path.exists():
            with open(path, newline="") as f:
                count += max(0, sum(1 for _ in f) - 1)
    return count
