"""A run's checkpoint, written so that a crash at any point leaves a whole one, and files written atomically.

``checkpoint/`` holds the model (with every optimizer), the replay buffer, ``random_state.pkl`` (every random
generator training draws from, and the training env itself) and ``state.json``. It is written whole into
``checkpoint.new/`` and swapped in by renames (:func:`write_checkpoint`); :func:`recover_checkpoint` finishes or
undoes one a crash interrupted. A checkpoint without ``random_state.pkl`` (an earlier runner's) resumes with a
fresh episode and generators reseeded from the episode number instead.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np

CHECKPOINT_FILES = ("model.zip", "replay_buffer.pkl")  # what checkpoint/ holds beside state.json ...
RANDOM_STATE_FILE = "random_state.pkl"  # ... and this (none in an earlier runner's checkpoints)


def save_random_state(model, ckpt: Path) -> None:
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


def load_random_state(ckpt: Path) -> dict[str, Any] | None:
    import cloudpickle

    path = ckpt / RANDOM_STATE_FILE
    return cloudpickle.loads(path.read_bytes()) if path.exists() else None


def restore_random_state(model, saved: dict[str, Any]) -> None:
    """After ``load`` (which reseeds everything with the run's seed): the generators as they were."""
    import random

    import torch as th

    np.random.set_state(saved["numpy"])
    th.set_rng_state(saved["torch"])
    random.setstate(saved["python"])
    model.action_space.np_random.bit_generator.state = saved["action_space"]
    model._last_obs, model._last_episode_starts = saved["last_obs"], saved["last_episode_starts"]


def checkpoint_neighbours(ckpt: Path) -> tuple[Path, Path]:
    """``checkpoint.new/`` (a checkpoint being written) and ``checkpoint.old/`` (the one it replaces)."""
    return ckpt.with_name(ckpt.name + ".new"), ckpt.with_name(ckpt.name + ".old")


def recover_checkpoint(ckpt: Path) -> None:
    """Finish or undo a checkpoint that a crash interrupted (see :func:`write_checkpoint`): a complete
    ``checkpoint.new/`` (its ``state.json`` is written last) left where ``checkpoint/`` was moved
    aside becomes the checkpoint, else the one moved aside goes back; what is left over goes."""
    new, old = checkpoint_neighbours(ckpt)
    if not ckpt.exists():
        if (new / "state.json").exists():
            os.replace(new, ckpt)
        elif old.exists():
            os.replace(old, ckpt)
    for leftover in (new, old):
        shutil.rmtree(leftover, ignore_errors=True)


def write_checkpoint(model, state: dict, ckpt: Path) -> None:
    """Write the checkpoint whole into ``checkpoint.new/`` (``state.json`` last), then put it in the
    place of ``ckpt``: ``ckpt`` is moved aside, the new one renamed to it, the old one removed. Each
    step is a rename, so a crash at any point leaves a whole checkpoint (the old or the new) for
    :func:`recover_checkpoint`, never a newer model beside an older ``state.json``."""
    new, old = checkpoint_neighbours(ckpt)
    for leftover in (new, old):
        shutil.rmtree(leftover, ignore_errors=True)
    new.mkdir()
    model.save(new / "model.zip")
    model.save_replay_buffer(new / "replay_buffer.pkl")
    save_random_state(model, new)
    write_json(new / "state.json", state)
    swap_in(ckpt)


def swap_in(ckpt: Path) -> None:
    """Put the whole ``checkpoint.new/`` (its ``state.json`` written last) in the place of ``ckpt``."""
    new, old = checkpoint_neighbours(ckpt)
    if ckpt.exists():
        os.replace(ckpt, old)
    os.replace(new, ckpt)
    shutil.rmtree(old, ignore_errors=True)


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``path`` through a temporary file renamed over it: a crash leaves the old text or the new."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def write_json(path: Path, data: dict) -> None:
    write_text_atomic(path, json.dumps(data, indent=1))
