"""What every tracking controller shares: SB3's ``predict`` and a documented view of the env.

A controller is built on the (single, not vectorised) RemusTracking env it will control. At each
``predict`` it reads, from ``env.unwrapped``:

- ``state``: the raw state ``[x, y, psi, u, v, r]`` (the normalised observation is not used:
  outside the normalisation box it is clipped);
- ``time``: the time of that state;
- ``reference_position(t)``: the reference at any time; its velocity and acceleration are
  central finite differences of it (:meth:`TrackingController.reference`);
- ``Ts``, ``coefficients``, ``action_space`` (the saturation bounds) where a controller needs them.

A new episode is recognised by the env's time going back to 0, and resets the controller's
internal state (integrators, adaptive weights).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import gymnasium as gym
import numpy as np

from envs.remus import MAX_RUDDER, RemusCoefficients, integrate
from envs.remus_tracking import RemusTrackingEnv

#: Finite-difference step of the reference derivatives (s).
DIFF_STEP = 1e-3


@lru_cache(maxsize=16)
def steady_turn_radius(coeffs: RemusCoefficients = RemusCoefficients(), rudder: float = MAX_RUDDER) -> float:
    """Steady turning radius (m) at a constant rudder angle, by simulation (9 N, 100 s).

    All forces of the model scale with u^2, so the radius is the same at every forward speed
    (6.05 m at the paper's 13.6 deg).
    """
    s = (0.0, 0.0, 0.0, 1.5, 0.0, 0.0)
    for _ in range(1000):
        s = integrate(s, (9.0, rudder), 0.1, coeffs)
    return math.hypot(s[3], s[4]) / abs(s[5])


class TrackingController:
    """Base class: subclasses implement :meth:`control` (raw time and state to a physical action)."""

    name = "controller"

    def __init__(self, env: gym.Env):
        env = env.unwrapped
        if not isinstance(env, RemusTrackingEnv):
            raise ValueError(f"{type(self).__name__} needs a RemusTracking env, got {type(env).__name__}")
        self.env: RemusTrackingEnv = env
        self.low = env.action_space.low.astype(np.float64)
        self.high = env.action_space.high.astype(np.float64)
        self._last_time: float | None = None
        # vehicle constants the feed-forward laws use
        coeffs = env.coefficients
        self.delta_max = float(self.high[1])
        self.rudder_ff = steady_turn_radius(coeffs, self.delta_max) * self.delta_max  # R delta_max (m rad)
        self.drag = -coeffs.Xuu  # thrust = drag u|u| holds speed u
        self.m1 = coeffs.m - coeffs.Xud  # surge inertia with added mass

    # -- SB3's interface --------------------------------------------------------------------
    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True):
        """The action for the env's current state, shaped like SB3's (``[2]`` or ``[1, 2]``)."""
        t = self.env.time
        if self._last_time is None or t <= 0.0 or t < self._last_time:
            self.reset()
        self._last_time = t
        action = np.clip(np.asarray(self.control(t, self.env.state), dtype=np.float64), self.low, self.high)
        action = action.astype(np.float32)
        if np.ndim(observation) == 2:
            action = action[None]
        return action, state

    def reset(self) -> None:
        """Forget the previous episode (called at its first step)."""

    def control(self, t: float, state: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    # -- what controllers use ---------------------------------------------------------------
    def reference(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference position, velocity and acceleration at time ``t`` (central differences)."""
        h = DIFF_STEP
        d0 = self.env.reference_position(t)
        dp = self.env.reference_position(t + h)
        dm = self.env.reference_position(t - h)
        return d0, (dp - dm) / (2 * h), (dp - 2 * d0 + dm) / (h * h)

    def guidance(self, t: float, state: np.ndarray, k_pos: float, v_corr_max: float) -> tuple[float, float, float]:
        """Velocity-field guidance on the moving reference point, shared by the controllers.

        Commanded velocity ``v_cmd = v_d - k e / sqrt(1 + (k |e| / v_max)^2)`` (the correction saturates
        at ``v_max``); returns the desired yaw (course of ``v_cmd`` minus the sideslip angle: crab-angle
        compensation), the desired speed ``|v_cmd|`` and the reference's course rate (curvature
        feed-forward, ``(v_d x a_d) / |v_d|^2``).
        """
        x, y, _psi, u, v, _r = state
        d, vd, ad = self.reference(t)
        e = np.array([x, y]) - d
        v_cmd = vd - k_pos * e / math.sqrt(1.0 + (k_pos * float(np.hypot(*e)) / v_corr_max) ** 2)
        sideslip = math.atan2(v, u) if abs(u) > 1e-3 else 0.0
        psi_d = math.atan2(v_cmd[1], v_cmd[0]) - sideslip
        speed = float(np.hypot(*vd))
        course_rate = float(vd[0] * ad[1] - vd[1] * ad[0]) / max(speed, 1e-6) ** 2
        return psi_d, float(np.hypot(*v_cmd)), course_rate
