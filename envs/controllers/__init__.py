"""Baseline tracking controllers for RemusTracking, all with SB3's ``predict``.

They know the vehicle and the trajectory (the algorithm package does not). Build one on the env it
will control: ``LOSPID(env)``, ``PIDNN(env)``, ``RBFNN(env)``, ``NMPC(env)``; or by name with
:func:`make_controller`.
"""

from __future__ import annotations

import gymnasium as gym

from envs.controllers.base import TrackingController, steady_turn_radius
from envs.controllers.los_pid import LOSPID
from envs.controllers.nmpc import NMPC
from envs.controllers.pidnn import PIDNN
from envs.controllers.rbfnn import RBFNN

CONTROLLERS: dict[str, type[TrackingController]] = {c.name: c for c in (LOSPID, PIDNN, RBFNN, NMPC)}


def make_controller(name: str, env: gym.Env, **kwargs) -> TrackingController:
    """A controller by name (``los-pid``, ``pidnn``, ``rbf-nn``, ``nmpc``) on ``env``."""
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; choose one of {sorted(CONTROLLERS)}")
    return CONTROLLERS[name](env, **kwargs)


__all__ = ["CONTROLLERS", "LOSPID", "NMPC", "PIDNN", "RBFNN", "TrackingController", "make_controller", "steady_turn_radius"]
