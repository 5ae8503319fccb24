"""NMPC oracle: nonlinear model-predictive control with the exact model and the paper's cost.

It knows what a model-free learner does not (the model, the coefficients, the future reference),
so its cost is a reference for what is achievable. Solved with CasADi + IPOPT (``pip install casadi``,
the ``control`` extra).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from envs.remus import _integrate
from sb3_mpqdpg.controllers.base import TrackingController


class NMPC(TrackingController):
    """Receding-horizon optimal control over ``horizon`` control periods.

    At every step it solves, by multiple shooting with the env's own integrator (same method and
    substeps, as CasADi expressions through :func:`envs.remus._integrate`),

        min sum_{i=0}^{N-1} (e_i' e_i + tau_i' H tau_i) + e_N' e_N
        s.t.  x_{i+1} = F(x_i, tau_i),  low <= tau_i <= high,

    with ``e_i`` the position error against the known future reference ``d(t + i Ts)``: the paper's
    stage cost (eq. 14) and input bounds. Applies ``tau_0``; the next solve is warm-started with the
    shifted solution. ``horizon=20`` (2 s at Ts = 0.1 s) is ours.
    """

    name = "nmpc"

    def __init__(self, env: gym.Env, horizon: int = 20, max_iter: int = 200):
        super().__init__(env)
        try:
            import casadi as ca
        except ImportError as exc:  # pragma: no cover - depends on the install
            raise ImportError("NMPC needs CasADi: pip install casadi (or the 'control' extra)") from exc
        if not (isinstance(horizon, int) and horizon >= 1):
            raise ValueError(f"horizon must be an integer >= 1, got {horizon!r}")
        self.horizon = horizon
        e = self.env
        opti = ca.Opti()
        X = opti.variable(6, horizon + 1)
        U = opti.variable(2, horizon)
        x0 = opti.parameter(6)
        ref = opti.parameter(2, horizon + 1)
        k = e.coefficients._scalar_constants
        H = ca.DM(e.H)
        cost = 0
        opti.subject_to(X[:, 0] == x0)
        for i in range(horizon):
            nxt = _integrate(*(X[j, i] for j in range(6)), U[0, i], U[1, i], e.Ts, k, e.integrator, e.substeps,
                             ca.cos, ca.sin)  # fmt: skip
            opti.subject_to(X[:, i + 1] == ca.vertcat(*nxt))
            err = X[0:2, i] - ref[:, i]
            cost += ca.dot(err, err) + ca.mtimes([U[:, i].T, H, U[:, i]])
        err = X[0:2, horizon] - ref[:, horizon]
        opti.minimize(cost + ca.dot(err, err))
        opti.subject_to(opti.bounded(self.low[0], U[0, :], self.high[0]))
        opti.subject_to(opti.bounded(self.low[1], U[1, :], self.high[1]))
        opti.solver("ipopt", {"print_time": False, "expand": True}, {"print_level": 0, "max_iter": max_iter, "sb": "yes"})
        self._opti, self._X, self._U, self._x0, self._ref = opti, X, U, x0, ref
        self.failures = 0

    def reset(self) -> None:
        self._guess: tuple[np.ndarray, np.ndarray] | None = None

    def control(self, t: float, state: np.ndarray) -> np.ndarray:
        opti, N, Ts = self._opti, self.horizon, self.env.Ts
        opti.set_value(self._x0, state)
        opti.set_value(self._ref, np.stack([self.env.reference_position(t + i * Ts) for i in range(N + 1)], axis=1))
        if self._guess is None:
            xs = np.repeat(np.asarray(state)[:, None], N + 1, axis=1)
            us = np.zeros((2, N))
        else:
            xs, us = self._guess
        opti.set_initial(self._X, xs)
        opti.set_initial(self._U, us)
        try:
            sol = opti.solve()
            xs, us = sol.value(self._X), sol.value(self._U).reshape(2, N)
        except RuntimeError:  # IPOPT did not converge: take its last iterate
            self.failures += 1
            xs, us = opti.debug.value(self._X), opti.debug.value(self._U).reshape(2, N)
        self._guess = (np.concatenate([xs[:, 1:], xs[:, -1:]], axis=1), np.concatenate([us[:, 1:], us[:, -1:]], axis=1))
        return us[:, 0]
