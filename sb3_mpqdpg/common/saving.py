"""Saving a model for replay only: the policy's weights without the optimizers' moments."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from stable_baselines3.common.base_class import BaseAlgorithm


def _optimizers(model: BaseAlgorithm) -> list:
    names, _ = model._get_torch_save_params()
    found = []
    for name in names:
        obj = model
        for attr in name.split("."):
            obj = getattr(obj, attr)
        if hasattr(obj, "state") and hasattr(obj, "param_groups"):
            found.append(obj)
    return found


def save_policy_only(model: BaseAlgorithm, path: str | Path) -> None:
    """``model.save(path)`` with every optimizer's state (Adam's moments: as large as the networks
    again, twice) left out, and the model left as it was: what a replayed agent or a snapshot for
    :mod:`sb3_mpqdpg.diagnostics` needs. The zip loads with ``Algo.load`` like any other; training it
    further restarts Adam's moments."""
    optimizers = _optimizers(model)
    states = [opt.state for opt in optimizers]
    try:
        for opt in optimizers:
            opt.state = defaultdict(dict)
        model.save(path)
    finally:
        for opt, state in zip(optimizers, states, strict=True):
            opt.state = state
