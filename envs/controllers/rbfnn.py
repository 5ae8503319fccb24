"""RBF-NN: an adaptive radial-basis-function neural network controller (sliding surface, leakage)."""

from __future__ import annotations

import itertools

import gymnasium as gym
import numpy as np

from envs.remus import wrap_angle
from envs.controllers.base import TrackingController


class RBFNetwork:
    """Gaussian basis ``h_i(z) = exp(-|(z - c_i) / scale|^2 / 2)`` on a grid of centres, weights adapted online."""

    def __init__(self, grids: list[list[float]], scale: np.ndarray):
        self.centers = np.array(list(itertools.product(*grids)))  # [L, dim]
        self.scale = np.asarray(scale, dtype=np.float64)
        self.weights = np.zeros(len(self.centers))

    def adapt(self, h: np.ndarray, s: float, step: float, sigma: float) -> None:
        """One period of ``W_dot = Gamma (h s - sigma W)`` (``step = Ts Gamma``): the leakage is integrated
        exactly (``W <- exp(-step sigma) W``), so no gain makes the discrete law unstable."""
        self.weights *= np.exp(-step * sigma)
        self.weights += step * h * s

    def basis(self, z: np.ndarray) -> np.ndarray:
        d = (np.asarray(z) - self.centers) / self.scale
        return np.exp(-0.5 * np.einsum("ij,ij->i", d, d))


class RBFNN(TrackingController):
    """Adaptive RBF-NN sliding-mode control of yaw rate and surge, on top of the LOS guidance.

    - heading: sliding variable ``s = r_cmd - r`` with ``r_cmd = r_ff + lam wrap(psi_d - psi)``
      (i.e. ``s = e_dot + lam e`` of the heading error); ``delta = -((R delta_max / u) r_cmd + k_s s + W'h(z))``,
      ``z = [e_psi, r, u]``; weight law ``W_dot = Gamma (h(z) s - sigma W)`` (sigma-leakage keeps W bounded).
    - surge: ``s_u = u_d - u``; ``thrust = -X_{u|u|} u_d |u_d| + m_1 k_u s_u + W_u'h(z_u)``, ``z_u = [u, s_u]``,
      ``W_u_dot = Gamma_u (h(z_u) s_u - sigma W_u)``.

    The weights start at zero each episode and are integrated with the env's Ts. Gains (ours):
    ``lam=1.2``, ``k_s=4.0``, ``gamma=0.05``, ``k_u=3.0``, ``gamma_u=10.0``, ``sigma=0.1``; basis 5 x 5 x 3
    (heading) and 5 x 5 (surge). Guidance as :class:`~envs.controllers.LOSPID`'s.
    """

    name = "rbf-nn"

    def __init__(self, env: gym.Env, lam: float = 1.2, k_s: float = 4.0, gamma: float = 0.05, k_u: float = 3.0,
                 gamma_u: float = 10.0, sigma: float = 0.1, k_pos: float = 0.5, v_corr_max: float = 1.5,
                 u_min: float = 0.3, u_max: float = 3.0):  # fmt: skip
        super().__init__(env)
        for name, value in dict(lam=lam, k_s=k_s, gamma=gamma, k_u=k_u, gamma_u=gamma_u, sigma=sigma).items():
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be >= 0, got {value!r}")
        self.lam, self.k_s, self.gamma, self.k_u, self.gamma_u, self.sigma = lam, k_s, gamma, k_u, gamma_u, sigma
        self.k_pos, self.v_corr_max, self.u_min, self.u_max = k_pos, v_corr_max, u_min, u_max
        self.heading_net = RBFNetwork([[-1.0, -0.5, 0.0, 0.5, 1.0], [-1.0, -0.5, 0.0, 0.5, 1.0], [0.5, 1.5, 2.5]],
                                      scale=np.array([0.5, 0.5, 1.0]))  # fmt: skip
        self.surge_net = RBFNetwork([[0.0, 0.75, 1.5, 2.25, 3.0], [-1.0, -0.5, 0.0, 0.5, 1.0]], scale=np.array([0.75, 0.5]))

    def reset(self) -> None:
        self.heading_net.weights[:] = 0.0
        self.surge_net.weights[:] = 0.0

    def control(self, t: float, state: np.ndarray) -> np.ndarray:
        _x, _y, psi, u, _v, r = state
        Ts = self.env.Ts
        psi_d, speed_cmd, r_ff = self.guidance(t, state, self.k_pos, self.v_corr_max)
        e_psi = wrap_angle(psi_d - psi)
        r_cmd = r_ff + self.lam * e_psi
        s = r_cmd - r
        h = self.heading_net.basis(np.array([e_psi, r, u]))
        delta = -(self.rudder_ff / max(u, self.u_min) * r_cmd + self.k_s * s + self.heading_net.weights @ h)
        self.heading_net.adapt(h, s, Ts * self.gamma, self.sigma)

        u_d = min(max(speed_cmd, self.u_min), self.u_max)
        s_u = u_d - u
        h_u = self.surge_net.basis(np.array([u, s_u]))
        thrust = self.drag * u_d * abs(u_d) + self.m1 * self.k_u * s_u + self.surge_net.weights @ h_u
        self.surge_net.adapt(h_u, s_u, Ts * self.gamma_u, self.sigma)
        return np.array([thrust, delta])
