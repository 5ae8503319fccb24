"""LOS-PID: line-of-sight guidance on the moving reference point with a PD yaw-rate rudder law."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from envs.controllers.base import TrackingController, guidance_many
from envs.remus import wrap_angle


class LOSPID(TrackingController):
    """Line-of-sight guidance + PD rudder + surge law with drag feed-forward.

    - Guidance (:meth:`TrackingController.guidance`): commanded velocity towards the *moving*
      reference point, its course minus the sideslip angle (crab-angle compensation), and the
      reference's course rate as feed-forward.
    - Rudder: ``r_cmd = r_ff + k_psi wrap(psi_d - psi)``;
      ``delta = -(R delta_max / u) r_cmd - k_r (r_cmd - r)``: the first term is the steady-turn
      feed-forward (radius R at full rudder ``delta_max``, the same at every speed), the second a
      proportional yaw-rate loop (the PD of the heading loop). The minus signs: a positive rudder
      angle turns to a negative yaw rate.
    - Surge: ``thrust = -X_{u|u|} u_d |u_d| + m_1 k_u (u_d - u)`` (drag feed-forward + P), with the
      desired speed ``u_d`` = the commanded speed clipped to [u_min, u_max].

    Gains (ours, tuned by hand on RT1 and RT2 from the paper's starts, see docs/controllers.md):
    ``k_pos=0.5`` 1/s, ``v_corr_max=1.5`` m/s, ``k_psi=1.2`` 1/s, ``k_r=4.0`` rad s, ``k_u=3.0`` 1/s,
    ``u_min=0.3``, ``u_max=3.0`` m/s (a grid search over k_pos, k_psi, k_r, v_corr_max, u_max, k_u
    on 6 random starts of each trajectory).
    """

    name = "los-pid"

    def __init__(self, env: gym.Env, k_pos: float = 0.5, v_corr_max: float = 1.5, k_psi: float = 1.2,
                 k_r: float = 4.0, k_u: float = 3.0, u_min: float = 0.3, u_max: float = 3.0):  # fmt: skip
        super().__init__(env)
        for name, value in dict(k_pos=k_pos, v_corr_max=v_corr_max, k_psi=k_psi, k_u=k_u, u_min=u_min, u_max=u_max).items():
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number, got {value!r}")
        if not (math.isfinite(k_r) and k_r >= 0):
            raise ValueError(f"k_r must be >= 0, got {k_r!r}")
        if u_min >= u_max:
            raise ValueError(f"u_min must be < u_max, got {u_min!r} >= {u_max!r}")
        self.k_pos, self.v_corr_max, self.k_psi, self.k_r = k_pos, v_corr_max, k_psi, k_r
        self.k_u, self.u_min, self.u_max = k_u, u_min, u_max

    vectorised = True

    def control(self, t: float, state: np.ndarray) -> np.ndarray:
        d, vd, ad = self.reference(t)
        return self.control_many(t, np.asarray(state)[None], d[None], vd[None], ad[None])[0]

    def control_many(self, t: float, states: np.ndarray, d: np.ndarray, vd: np.ndarray, ad: np.ndarray) -> np.ndarray:
        psi, u, r = states[:, 2], states[:, 3], states[:, 5]
        psi_d, speed_cmd, r_ff = guidance_many(states, d, vd, ad, self.k_pos, self.v_corr_max)
        r_cmd = r_ff + self.k_psi * wrap_angle(psi_d - psi)
        delta = -self.rudder_ff / np.maximum(u, self.u_min) * r_cmd - self.k_r * (r_cmd - r)
        u_d = np.clip(speed_cmd, self.u_min, self.u_max)
        thrust = self.drag * u_d * np.abs(u_d) + self.m1 * self.k_u * (u_d - u)
        return np.stack([thrust, delta], axis=1)
