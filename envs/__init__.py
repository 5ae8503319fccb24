"""REMUS AUV trajectory-tracking environments (Shi et al., MPQ-DPG, IEEE TNNLS).

Importing this package registers ``RemusTracking-v0`` (keyword ``trajectory``, default ``"RT1"``),
``RemusTracking-RT1-v0`` and ``RemusTracking-RT2-v0`` with Gymnasium.
"""

from gymnasium.envs.registration import register, registry

from envs.remus import MAX_RUDDER, MAX_THRUST, RemusCoefficients, integrate, saturate, state_derivative
from envs.remus_tracking import RemusTrackingEnv
from envs.trajectories import FIXED_STARTS, PAPER_FIXED_START, PAPER_TASKS, InitialStateRanges, rt1, rt2

ENV_IDS = ("RemusTracking-v0", "RemusTracking-RT1-v0", "RemusTracking-RT2-v0")

for _env_id, _trajectory in zip(ENV_IDS, ("RT1", "RT1", "RT2"), strict=True):
    if _env_id not in registry:
        register(id=_env_id, entry_point="envs.remus_tracking:RemusTrackingEnv", kwargs={"trajectory": _trajectory})

__all__ = [
    "ENV_IDS",
    "FIXED_STARTS",
    "MAX_RUDDER",
    "MAX_THRUST",
    "PAPER_FIXED_START",
    "PAPER_TASKS",
    "InitialStateRanges",
    "RemusCoefficients",
    "RemusTrackingEnv",
    "integrate",
    "rt1",
    "rt2",
    "saturate",
    "state_derivative",
]
