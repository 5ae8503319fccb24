"""PIDNN: the PID neural network controller the paper compares with (Section V-B, Appendix B)."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator

import gymnasium as gym
import numpy as np

from envs.remus import wrap_angle
from envs.disturbances import NOMINAL
from envs.controllers.base import TrackingController

#: Appendix B: learning rates of the two groups of weights (input-hidden, hidden-output).
LR_INPUT_HIDDEN = 0.005
LR_HIDDEN_OUTPUT = 0.001
#: PSO search box of the initial hidden-output weights (Kp, Ki, Kd) of each channel (ours).
#: Starts (reset seeds) of the PSO cost episodes.
PSO_SEEDS = (0, 1, 2, 3)
PSO_BOUNDS = (np.zeros(6), np.array([3.0, 1.0, 1.0, 5.0, 2.0, 1.0]))  # heading (K_p, K_i, K_d), surge (...)


class PIDNNChannel:
    """One PIDNN: hidden P, I and D neurons fed by the channel's error, one linear output neuron.

    ``net_h = w_h e`` (w initialised to 1); P: ``o = net``, I: ``o <- o + net Ts``, D:
    ``o = (net - net_prev) / Ts``, each limited to ``+-limit``; output ``v = sum_h w'_h o_h``.
    Online back-propagation of ``J = e^2 / 2`` with the plant's gain sign for the unknown
    Jacobian dy/dv (Shu's PIDNN), learning rates 0.005 (input-hidden) and 0.001 (hidden-output).
    """

    def __init__(self, w_out: np.ndarray, Ts: float, limit: float = 10.0, plant_sign: float = 1.0):
        self.w_out0 = np.asarray(w_out, dtype=np.float64).copy()
        self.Ts, self.limit, self.plant_sign = Ts, limit, plant_sign
        self.reset()

    def reset(self) -> None:
        self.w_in = np.ones(3)
        self.w_out = self.w_out0.copy()
        self.integral = 0.0
        self.prev_net_d: float | None = None
        self.last: tuple[float, np.ndarray, np.ndarray] | None = None  # (input, outputs, unsaturated mask)

    def step(self, error: float) -> float:
        if self.last is not None:  # learn from the error that the previous output led to
            e_prev, o_prev, active = self.last
            g = error * self.plant_sign  # -dJ/dv
            self.w_in += LR_INPUT_HIDDEN * g * self.w_out * active * e_prev
            self.w_out += LR_HIDDEN_OUTPUT * g * o_prev
        net_p, net_i, net_d = self.w_in * error
        self.integral = float(np.clip(self.integral + net_i * self.Ts, -self.limit, self.limit))
        deriv = 0.0 if self.prev_net_d is None else (net_d - self.prev_net_d) / self.Ts
        self.prev_net_d = net_d
        raw = np.array([net_p, self.integral, deriv])
        o = np.clip(raw, -self.limit, self.limit)
        self.last = (error, o, (np.abs(raw) < self.limit).astype(np.float64))
        return float(self.w_out @ o)


class PIDNN(TrackingController):
    """Two PIDNN channels on top of the LOS guidance: heading -> rudder, surge speed -> thrust.

    - heading: ``e = wrap(psi_d - psi)``; ``delta = -(R delta_max / u) r_ff - v_psi`` (the steady-turn
      feed-forward of the reference's course rate, then the network's output; positive rudder turns
      to negative yaw rate, hence the signs);
    - surge: ``e = u_d - u``; ``thrust = -X_{u|u|} u_d |u_d| + m_1 v_u``.

    The initial hidden-output weights (K_p, K_i, K_d of both channels) are found by particle swarm
    optimisation (pyswarms' global-best PSO, 12 particles x 12 iterations, fixed seed) on the env's
    own task: total cost of 20-s episodes from four seeded starts. Pass ``weights`` to skip it.
    Guidance gains as :class:`~envs.controllers.LOSPID`'s.
    """

    name = "pidnn"

    def __init__(self, env: gym.Env, weights: np.ndarray | None = None, k_pos: float = 0.5, v_corr_max: float = 1.5,
                 u_min: float = 0.3, u_max: float = 3.0):  # fmt: skip
        super().__init__(env)
        self.k_pos, self.v_corr_max, self.u_min, self.u_max = k_pos, v_corr_max, u_min, u_max
        if weights is None:
            weights = pso_initial_weights(self.env.spawn(episode_steps=max(1, round(20.0 / self.env.Ts)), render_mode=None))
        weights = np.asarray(weights, dtype=np.float64)
        if weights.shape != (6,) or not np.all(np.isfinite(weights)):
            raise ValueError(f"weights must be 6 finite numbers (heading K_p, K_i, K_d, surge K_p, K_i, K_d), got {weights!r}")
        self.weights = weights
        self.heading = PIDNNChannel(weights[:3], self.env.Ts)
        self.surge = PIDNNChannel(weights[3:], self.env.Ts)

    def reset(self) -> None:
        self.heading.reset()
        self.surge.reset()

    def control(self, t: float, state: np.ndarray) -> np.ndarray:
        _x, _y, psi, u, _v, _r = state
        psi_d, speed_cmd, r_ff = self.guidance(t, state, self.k_pos, self.v_corr_max)
        v_psi = self.heading.step(wrap_angle(psi_d - psi))
        delta = -self.rudder_ff / max(u, self.u_min) * r_ff - v_psi
        u_d = min(max(speed_cmd, self.u_min), self.u_max)
        thrust = self.drag * u_d * abs(u_d) + self.m1 * self.surge.step(u_d - u)
        return np.array([thrust, delta])


_PSO_CACHE: dict[tuple, np.ndarray] = {}

#: pyswarms' own logging set-up adds a console handler and a ``report.log`` file in the working
#: directory to the *root* logger; with this configuration (read from ``LOG_CFG``, the variable
#: pyswarms looks up) its messages go nowhere and no other logger is touched.
_PYSWARMS_LOGGING = """\
version: 1
disable_existing_loggers: false
handlers: {null: {class: logging.NullHandler}}
loggers: {pyswarms: {handlers: [null], propagate: false}}
"""


@contextlib.contextmanager
def _quiet_pyswarms() -> Iterator[None]:
    previous = os.environ.get("LOG_CFG")
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "pyswarms-logging.yml")
        with open(path, "w") as f:
            f.write(_PYSWARMS_LOGGING)
        os.environ["LOG_CFG"] = path
        try:
            yield
        finally:
            if previous is None:
                os.environ.pop("LOG_CFG", None)
            else:
                os.environ["LOG_CFG"] = previous


def _pso(env) -> np.ndarray:
    def cost(particles: np.ndarray) -> np.ndarray:
        out = []
        for w in particles:
            controller = PIDNN(env, weights=w)
            total = 0.0
            for seed in PSO_SEEDS:
                obs, _ = env.reset(seed=seed)
                done = False
                while not done:
                    obs, reward, terminated, truncated, _ = env.step(controller.predict(obs)[0])
                    total -= reward
                    done = terminated or truncated
            out.append(total)
        return np.array(out)

    state = np.random.get_state()
    np.random.seed(0)  # pyswarms draws from numpy's global generator
    try:
        with _quiet_pyswarms():
            from pyswarms.single import GlobalBestPSO  # its modules set logging up on import

            optimizer = GlobalBestPSO(
                n_particles=12, dimensions=6, options={"c1": 1.5, "c2": 1.5, "w": 0.7}, bounds=PSO_BOUNDS
            )
            _, best = optimizer.optimize(cost, iters=12, verbose=False)
    finally:
        np.random.set_state(state)
    return np.asarray(best, dtype=np.float64)


def pso_initial_weights(env) -> np.ndarray:
    """PSO over the initial hidden-output weights on ``env``'s nominal task (without its disturbances: the
    controller is designed on the nominal model, as every other; cached per task in this process)."""
    e = env.unwrapped
    key = (e.trajectory_name, e.reference, e.Ts, e.episode_steps, e.coefficients, e._thrust_low, e._thrust_high, e._rudder_max)
    if key not in _PSO_CACHE:
        _PSO_CACHE[key] = _pso(e.spawn(**NOMINAL))
    return _PSO_CACHE[key].copy()
