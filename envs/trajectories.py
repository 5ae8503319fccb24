"""Reference trajectories of Section V and the paper's per-trajectory task settings.

A reference trajectory is any callable ``d(t) -> [x_d, y_d]`` (metres, time in seconds).
No Gymnasium in here: controllers and analysis code use these directly.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

Trajectory = Callable[[float], "np.ndarray | tuple[float, float]"]


def rt1(t: float) -> np.ndarray:
    """RT1, the asymptotic helix of Section V: radius 15 - 0.1 t, angular rate pi/20 rad/s."""
    radius = 15.0 - 0.1 * t
    return np.array([radius * math.cos(math.pi / 20.0 * t), radius * math.sin(math.pi / 20.0 * t)])


def rt2(t: float) -> np.ndarray:
    """RT2, the sine curve of Section V: x = 0.8 t - 40, y = 10 sin(pi t / 25)."""
    return np.array([0.8 * t - 40.0, 10.0 * math.sin(math.pi / 25.0 * t)])


@dataclass(frozen=True)
class InitialStateRanges:
    """Uniform ranges ``(low, high)`` of the initial state; the paper's values by default.

    Section V: initial yaw in [pi/4, 3pi/4] and (u, v, r) in ([1, 1.5], [-0.3, 0.3], [-0.2, 0.2])
    for both trajectories; the position range depends on the trajectory (see :data:`PAPER_TASKS`).
    """

    x: tuple[float, float]
    y: tuple[float, float]
    psi: tuple[float, float] = (math.pi / 4, 3 * math.pi / 4)
    u: tuple[float, float] = (1.0, 1.5)
    v: tuple[float, float] = (-0.3, 0.3)
    r: tuple[float, float] = (-0.2, 0.2)

    def __post_init__(self) -> None:
        for name in ("x", "y", "psi", "u", "v", "r"):
            low, high = getattr(self, name)
            if not (math.isfinite(low) and math.isfinite(high) and low <= high):
                raise ValueError(f"initial_state_ranges[{name!r}] must be finite with low <= high, got {(low, high)}")

    @property
    def low(self) -> np.ndarray:
        return np.array([self.x[0], self.y[0], self.psi[0], self.u[0], self.v[0], self.r[0]])

    @property
    def high(self) -> np.ndarray:
        return np.array([self.x[1], self.y[1], self.psi[1], self.u[1], self.v[1], self.r[1]])


@dataclass(frozen=True)
class TrackingTask:
    """A reference trajectory with its initial-state distribution and position normalisation box."""

    reference: Trajectory
    initial_state_ranges: InitialStateRanges
    #: ``((x_min, x_max), (y_min, y_max))`` used to normalise positions to [-1, 1] (ours: the paper
    #: gives no bounds). Each box holds the whole reference and the start region with >= 10 m to spare.
    position_bounds: tuple[tuple[float, float], tuple[float, float]]


#: The fixed start of the paper's PIDNN / RBF-NN / MPQ-DPG comparison on RT1 (Section V-B), as
#: ``reset(options=...)`` takes it.
PAPER_FIXED_START = {"eta": [16.0, -1.0, math.pi / 3], "phi": [1.0, 0.1, 0.0]}

#: One fixed start per task for replays and demos: RT1 the paper's; RT2 the centre of the paper's
#: start region (ours: the paper gives no fixed start for RT2).
FIXED_STARTS = {"RT1": PAPER_FIXED_START, "RT2": {"eta": [-40.0, 0.0, math.pi / 2], "phi": [1.25, 0.0, 0.0]}}

#: The paper's two tasks (Section V). Start regions: ([14, 16], [-1, 1]) for RT1 and
#: ([-41, -39], [-1, 1]) for RT2.
PAPER_TASKS: dict[str, TrackingTask] = {
    "RT1": TrackingTask(rt1, InitialStateRanges(x=(14.0, 16.0), y=(-1.0, 1.0)), ((-30.0, 30.0), (-30.0, 30.0))),
    "RT2": TrackingTask(rt2, InitialStateRanges(x=(-41.0, -39.0), y=(-1.0, 1.0)), ((-60.0, 60.0), (-30.0, 30.0))),
}
