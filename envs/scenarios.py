"""Named robustness scenarios (ours): env options of :mod:`envs.disturbances` that a suite evaluates every
controller under (``python -m sb3_mpqdpg.robustness``, ``python -m sb3_mpqdpg.evaluate --scenario NAME``).

Each is a mapping of :class:`envs.remus_tracking.RemusTrackingEnv` keyword arguments, added to the env's own.
The controllers keep the nominal model (``coefficients``); only the vehicle and what it measures change.
Every random quantity (the current's direction, the coefficients' factors, the noise) is drawn after the
episode's start, so ``reset(seed=i)`` starts every scenario from the same state.
"""

from __future__ import annotations

import math
from typing import Any

#: a navigation suite of a small AUV (DVL-aided INS, acoustic position fixes): 0.5 m, 2 deg, 5 cm/s, 1 deg/s
SENSOR_NOISE = {"x": 0.5, "y": 0.5, "psi": math.radians(2.0), "u": 0.05, "v": 0.05, "r": math.radians(1.0)}
#: the slowly varying current of the combined scenario: mean 0.2 m/s in a direction drawn per episode,
#: speed and direction Gauss-Markov with a 60 s time constant, 0.05 m/s and 10 deg standard deviations
VARYING_CURRENT = {"speed": 0.2, "model": "gauss-markov", "time_constant": 60.0, "speed_std": 0.05,
                   "direction_std": math.radians(10.0)}  # fmt: skip
RUDDER_RATE = math.radians(20.0)  # rad/s

SCENARIOS: dict[str, dict[str, Any]] = {
    "nominal": {},
    "current-0.2": {"current": {"speed": 0.2}},
    "current-0.5": {"current": {"speed": 0.5}},
    "coefficients-20": {"coefficient_uncertainty": 0.2},
    "coefficients-40": {"coefficient_uncertainty": 0.4},
    "sensor-noise": {"sensor_noise": SENSOR_NOISE},
    "rudder-rate-20": {"max_rudder_rate": RUDDER_RATE},
    "combined": {
        "current": VARYING_CURRENT,
        "coefficient_uncertainty": 0.2,
        "sensor_noise": SENSOR_NOISE,
        "max_rudder_rate": RUDDER_RATE,
        "thrust_time_constant": 0.5,
    },
}

#: What each scenario is, for tables and figures.
DESCRIPTIONS = {
    "nominal": "still water, the nominal model, exact measurements, ideal actuators",
    "current-0.2": "a constant 0.2 m/s current, its direction drawn per episode",
    "current-0.5": "a constant 0.5 m/s current, its direction drawn per episode",
    "coefficients-20": "every hydrodynamic coefficient scaled by its own factor in [0.8, 1.2] per episode",
    "coefficients-40": "every hydrodynamic coefficient scaled by its own factor in [0.6, 1.4] per episode",
    "sensor-noise": "Gaussian noise: position 0.5 m, heading 2 deg, u and v 0.05 m/s, r 1 deg/s",
    "rudder-rate-20": "the rudder limited to 20 deg/s",
    "combined": "a 0.2 m/s Gauss-Markov current, coefficients +-20 %, the sensor noise, rudder 20 deg/s and "
    "a 0.5 s thruster lag",
}


def scenario_kwargs(name: str) -> dict[str, Any]:
    """The env options of scenario ``name`` (a copy); ``ValueError`` naming the scenarios for an unknown one."""
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}: use one of {list(SCENARIOS)}")
    return {key: (dict(value) if isinstance(value, dict) else value) for key, value in SCENARIOS[name].items()}
