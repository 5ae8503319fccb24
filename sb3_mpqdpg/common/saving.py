"""Saving a model for replay only: the policy's weights without the optimizers' moments."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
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


@contextmanager
def _without_optional_targets(model: BaseAlgorithm) -> Iterator[None]:
    """The model as if built without MPQ-DPG's optional target networks (``target_tau``) while the block
    runs, then as it was. Models without them (MPQ-DPG's default), or whose targets are part of the
    algorithm (DDPG, TD3), are left alone."""
    policy = model.policy
    if getattr(model, "target_tau", None) is None or getattr(policy, "actor_target", None) is None:
        yield
        return
    kept = (model.target_tau, model.tau, model.policy_kwargs, policy.target_tau, policy.actor_target, policy.critic_target)
    try:
        model.target_tau, model.tau = None, 0.0
        model.policy_kwargs = {k: v for k, v in model.policy_kwargs.items() if k != "target_tau"}
        policy.target_tau = policy.actor_target = policy.critic_target = None
        yield
    finally:
        model.target_tau, model.tau, model.policy_kwargs, policy.target_tau, policy.actor_target, policy.critic_target = kept


def save_policy_only(model: BaseAlgorithm, path: str | Path, targets: bool = True) -> None:
    """``model.save(path)`` with every optimizer's state (Adam's moments: as large as the networks
    again, twice) left out, and the model left as it was: what a replayed agent or a snapshot for
    :mod:`sb3_mpqdpg.diagnostics` needs. The zip loads with ``Algo.load`` like any other; training it
    further restarts Adam's moments.

    With ``targets=False``, MPQ-DPG's optional target networks (``target_tau``, which never act) are left
    out too: the zip loads as a model without them, acting the same to the bit (a published agent)."""
    optimizers = _optimizers(model)
    states = [opt.state for opt in optimizers]
    try:
        for opt in optimizers:
            opt.state = defaultdict(dict)
        with nullcontext() if targets else _without_optional_targets(model):
            model.save(path)
    finally:
        for opt, state in zip(optimizers, states, strict=True):
            opt.state = state
