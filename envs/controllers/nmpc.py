"""NMPC oracle: nonlinear model-predictive control with the exact model and the paper's cost.

It knows what a model-free learner does not (the model, the coefficients, the future reference),
so its cost is a reference for what is achievable. Solved with CasADi + IPOPT (``pip install casadi``,
the ``control`` extra).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from envs.remus import integrate_unchecked
from envs.controllers.base import TrackingController
from envs.controllers.los_pid import LOSPID


class NMPC(TrackingController):
    """Receding-horizon optimal control over ``horizon`` control periods.

    At every step it solves, by multiple shooting with the env's own integrator (same method and
    substeps, as CasADi expressions through :func:`envs.remus.integrate_unchecked`),

        min sum_{i=0}^{N-1} (e_i' e_i + tau_i' H tau_i) + w_N e_N' e_N
        s.t.  x_{i+1} = F(x_i, tau_i),  low <= tau_i <= high,

    with ``e_i`` the position error against the known future reference ``d(t + i Ts)``: the paper's
    stage cost (eq. 15) and input bounds. Applies ``tau_0``. IPOPT starts from the better (by that
    cost) of two guesses: the previous solution shifted by one step, and a rollout of the LOS-PID
    controller over the horizon. Without the second, a short horizon falls into local minima on RT2's
    sharp peaks. ``horizon=40`` (4 s at Ts = 0.1 s) and the terminal weight ``w_N = 10`` (a
    cost-to-go for the error left at the horizon) are ours: with a 2-s horizon and ``w_N = 1`` the
    solver often prefers stopping the vehicle (the rudder loses authority at u = 0) to the
    short-term cost of accelerating, and the reference runs away (RT2, 20 random starts: mean
    -16 767 against LOS-PID's -669; measured). About 30 ms per step here.
    """

    name = "nmpc"

    def __init__(self, env: gym.Env, horizon: int = 40, terminal_weight: float = 10.0, max_iter: int = 200):
        super().__init__(env)
        try:
            import casadi as ca
        except ImportError as exc:  # pragma: no cover - depends on the install
            raise ImportError("NMPC needs CasADi: pip install casadi (or the 'control' extra)") from exc
        if not (isinstance(horizon, int) and horizon >= 1):
            raise ValueError(f"horizon must be an integer >= 1, got {horizon!r}")
        if not (np.isfinite(terminal_weight) and terminal_weight >= 0):
            raise ValueError(f"terminal_weight must be >= 0, got {terminal_weight!r}")
        self.horizon, self.terminal_weight = horizon, float(terminal_weight)
        e = self.env
        opti = ca.Opti()
        X = opti.variable(6, horizon + 1)
        U = opti.variable(2, horizon)
        x0 = opti.parameter(6)
        ref = opti.parameter(2, horizon + 1)
        k = e.coefficients.scalar_constants
        H = ca.DM(e.H)
        cost = 0
        opti.subject_to(X[:, 0] == x0)
        for i in range(horizon):
            nxt = integrate_unchecked(*(X[j, i] for j in range(6)), U[0, i], U[1, i], e.Ts, k, e.integrator, e.substeps,
                                      ca.cos, ca.sin)  # fmt: skip
            opti.subject_to(X[:, i + 1] == ca.vertcat(*nxt))
            err = X[0:2, i] - ref[:, i]
            cost += ca.dot(err, err) + ca.mtimes([U[:, i].T, H, U[:, i]])
        err = X[0:2, horizon] - ref[:, horizon]
        opti.minimize(cost + self.terminal_weight * ca.dot(err, err))
        opti.subject_to(opti.bounded(self.low[0], U[0, :], self.high[0]))
        opti.subject_to(opti.bounded(self.low[1], U[1, :], self.high[1]))
        opti.solver("ipopt", {"print_time": False, "expand": True}, {"print_level": 0, "max_iter": max_iter, "sb": "yes"})
        self._opti, self._X, self._U, self._x0, self._ref = opti, X, U, x0, ref
        self._guide = LOSPID(env)
        self.failures = 0

    def batched(self, envs):
        """None: one IPOPT problem at a time, so ``run_episodes`` runs NMPC's episodes one after another."""
        return None

    def reset(self) -> None:
        self._guess: tuple[np.ndarray, np.ndarray] | None = None

    def _rollout(
        self, state: np.ndarray, us: np.ndarray | None, t: float, ref: np.ndarray
    ) -> tuple[float, np.ndarray, np.ndarray]:
        """Simulate the horizon with inputs ``us`` (or the LOS-PID law if None): cost, states, inputs."""
        e, N = self.env, self.horizon
        k = e.coefficients.scalar_constants
        xs = np.empty((6, N + 1))
        xs[:, 0] = state
        out = np.empty((2, N))
        cost = 0.0
        for i in range(N):
            u = us[:, i] if us is not None else self._guide.control(t + i * e.Ts, xs[:, i])
            u = np.clip(u, self.low, self.high)
            out[:, i] = u
            err = xs[:2, i] - ref[:, i]
            cost += float(err @ err + u @ e.H @ u)
            xs[:, i + 1] = integrate_unchecked(*xs[:, i], u[0], u[1], e.Ts, k, e.integrator, e.substeps)
        err = xs[:2, N] - ref[:, N]
        cost += self.terminal_weight * float(err @ err)
        if not np.all(np.isfinite(xs)):
            cost = np.inf
        return cost, xs, out

    def control(self, t: float, state: np.ndarray) -> np.ndarray:
        opti, N, Ts = self._opti, self.horizon, self.env.Ts
        ref = np.stack([self.env.reference_position(t + i * Ts) for i in range(N + 1)], axis=1)
        opti.set_value(self._x0, state)
        opti.set_value(self._ref, ref)
        guesses = [self._rollout(state, None, t, ref)]
        if self._guess is not None:
            guesses.append(self._rollout(state, self._guess[1], t, ref))
        _, xs, us = min(guesses, key=lambda g: g[0])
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
