"""What every tracking controller shares: SB3's ``predict`` and a documented view of the env.

A controller is built on the (single, not vectorised) RemusTracking env it will control. At each
``predict`` it reads, from ``env.unwrapped``:

- ``measured_state``: the raw state ``[x, y, psi, u, v, r]`` as measured (the true state unless the env has
  ``sensor_noise``; the normalised observation is not used: outside the normalisation box it is clipped);
- ``time``: the time of that state;
- ``reference_position(t)``: the reference at any time; its velocity and acceleration are
  central finite differences of it (:meth:`TrackingController.reference`);
- ``Ts``, ``coefficients`` (the nominal model: with ``coefficient_uncertainty`` or ``plant_coefficients`` the
  vehicle differs from it), ``action_space`` (the saturation bounds) where a controller needs them.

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
        action = np.clip(np.asarray(self.control(t, self.env.measured_state), dtype=np.float64), self.low, self.high)
        action[0] = self.env.thrust_command(action[0])  # the env's thrust map (the paper's: the thrust itself)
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
        d, vd, ad = self.reference(t)
        psi_d, speed, course_rate = guidance_many(np.asarray(state)[None], d[None], vd[None], ad[None], k_pos, v_corr_max)
        return float(psi_d[0]), float(speed[0]), float(course_rate[0])

    # -- many envs at once (run side by side by an evaluation) -----------------------------
    def for_env(self, env: gym.Env) -> TrackingController:
        """This controller, with its gains and tuned weights, on another env (its own episode state)."""
        import copy

        return copy.deepcopy(self, {id(self.env): env.unwrapped})

    def batched(self, envs: list[gym.Env]) -> BatchedController | None:
        """The controller on ``envs`` side by side (None: it runs only one episode at a time)."""
        return BatchedController(self, envs)

    #: whether :meth:`control_many` is vectorised; otherwise a :class:`BatchedController` runs one clone per env
    vectorised = False

    def control_many(self, t: float, states: np.ndarray, d: np.ndarray, vd: np.ndarray, ad: np.ndarray) -> np.ndarray:
        """Inputs ``[N, 2]`` for the states ``[N, 6]`` at time ``t``, the references' positions, velocities and
        accelerations ``[N, 2]`` (``vectorised`` controllers only)."""
        raise NotImplementedError


def guidance_many(states: np.ndarray, d: np.ndarray, vd: np.ndarray, ad: np.ndarray, k_pos: float,
                  v_corr_max: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """:meth:`TrackingController.guidance` of ``N`` states ``[N, 6]`` against their references ``[N, 2]``: the
    desired yaw, the desired speed and the reference's course rate, each ``[N]``."""
    u, v = states[:, 3], states[:, 4]
    e = states[:, :2] - d
    scale = np.sqrt(1.0 + (k_pos * np.hypot(e[:, 0], e[:, 1]) / v_corr_max) ** 2)
    v_cmd = vd - k_pos * e / scale[:, None]
    sideslip = np.where(np.abs(u) > 1e-3, np.arctan2(v, u), 0.0)
    psi_d = np.arctan2(v_cmd[:, 1], v_cmd[:, 0]) - sideslip
    speed = np.hypot(vd[:, 0], vd[:, 1])
    course_rate = (vd[:, 0] * ad[:, 1] - vd[:, 1] * ad[:, 0]) / np.maximum(speed, 1e-6) ** 2
    return psi_d, np.hypot(v_cmd[:, 0], v_cmd[:, 1]), course_rate


class BatchedController:
    """A controller on ``N`` envs stepped side by side: one call gives every active env its input.

    A ``vectorised`` controller (LOS-PID) computes all inputs in one array expression; any other runs one clone
    per env (:meth:`TrackingController.for_env`), each with its own episode state (PIDNN's integrators, RBF-NN's
    adaptive weights). Either gives each env the input the controller alone would give it.
    """

    def __init__(self, controller: TrackingController, envs: list[gym.Env]):
        self.controller = controller
        self.clones = [controller.for_env(env) for env in envs]

    def act(self, indices: list[int], observations: np.ndarray) -> np.ndarray:
        """Inputs ``[len(indices), 2]`` (float32, saturated) for the envs ``indices`` (all at the same time)."""
        if not self.controller.vectorised:
            return np.stack([self.clones[i].predict(obs)[0] for i, obs in zip(indices, observations, strict=True)])
        clones = [self.clones[i] for i in indices]
        t = clones[0].env.time
        references = [clone.reference(t) for clone in self._distinct(clones)]
        d, vd, ad = (np.stack(parts) for parts in zip(*references, strict=True))
        if len(references) == 1:  # every env tracks the same reference
            d, vd, ad = (np.repeat(x, len(clones), axis=0) for x in (d, vd, ad))
        states = np.stack([clone.env.measured_state for clone in clones])
        actions = np.clip(self.controller.control_many(t, states, d, vd, ad), self.controller.low, self.controller.high)
        actions[:, 0] = clones[0].env.thrust_command(actions[:, 0])
        return actions.astype(np.float32)

    @staticmethod
    def _distinct(clones: list[TrackingController]) -> list[TrackingController]:
        """One clone if every env has the same reference (the paper's trajectories), else each."""
        first = clones[0].env.reference
        return clones[:1] if all(clone.env.reference is first for clone in clones) else clones
