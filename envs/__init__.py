"""REMUS AUV trajectory-tracking environments (Shi et al., MPQ-DPG, IEEE TNNLS).

Importing this package registers ``RemusTracking-v0`` (keyword ``trajectory``, default ``"RT1"``),
``RemusTracking-RT1-v0`` and ``RemusTracking-RT2-v0`` with Gymnasium, and ours, ``RemusTracking-Random-v0``
(``trajectory="random"``, ``observation="tracking"``: a new reference at every reset).
"""

from gymnasium.envs.registration import register, registry

from envs.disturbances import OceanCurrent, SensorNoise, perturb_coefficients
from envs.remus import MAX_RUDDER, MAX_THRUST, RemusCoefficients, integrate, saturate, state_derivative
from envs.remus_tracking import RemusTrackingEnv
from envs.scenarios import SCENARIOS, scenario_kwargs
from envs.trajectories import (
    FIXED_STARTS,
    PAPER_FIXED_START,
    PAPER_TASKS,
    RANDOM_FAMILIES,
    InitialStateRanges,
    RandomReference,
    draw_reference,
    rt1,
    rt2,
)

ENV_IDS = ("RemusTracking-v0", "RemusTracking-RT1-v0", "RemusTracking-RT2-v0", "RemusTracking-Random-v0")
_KWARGS = (
    {"trajectory": "RT1"},
    {"trajectory": "RT1"},
    {"trajectory": "RT2"},
    {"trajectory": "random", "observation": "tracking"},
)

for _env_id, _kwargs in zip(ENV_IDS, _KWARGS, strict=True):
    if _env_id not in registry:
        register(id=_env_id, entry_point="envs.remus_tracking:RemusTrackingEnv", kwargs=_kwargs)

__all__ = [
    "ENV_IDS",
    "FIXED_STARTS",
    "MAX_RUDDER",
    "MAX_THRUST",
    "PAPER_FIXED_START",
    "PAPER_TASKS",
    "RANDOM_FAMILIES",
    "SCENARIOS",
    "InitialStateRanges",
    "OceanCurrent",
    "RandomReference",
    "RemusCoefficients",
    "RemusTrackingEnv",
    "SensorNoise",
    "draw_reference",
    "integrate",
    "perturb_coefficients",
    "rt1",
    "rt2",
    "saturate",
    "scenario_kwargs",
    "state_derivative",
]
