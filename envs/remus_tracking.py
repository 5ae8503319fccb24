"""``RemusTracking``: the paper's REMUS trajectory-tracking task as a Gymnasium environment.

The env composes the vehicle model (:mod:`envs.remus`) and a reference trajectory
(:mod:`envs.trajectories`); it knows nothing of learning. See ``docs/environment.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from envs.disturbances import (
    Actuators,
    OceanCurrent,
    SensorNoise,
    check_probability,
    check_uncertainty,
    perturb_coefficients,
)
from envs.remus import INTEGRATORS, MAX_RUDDER, MAX_THRUST, RemusCoefficients, integrate_unchecked, wrap_angle
from envs.trajectories import (
    PAPER_TASKS,
    RANDOM_FAMILIES,
    RANDOM_MIN_RADIUS,
    RANDOM_RADIUS_LAW,
    RANDOM_START_HEADING,
    InitialStateRanges,
    TrackingTask,
    Trajectory,
    check_random_families,
    check_random_min_radius,
    check_random_radius_law,
    check_random_start_heading,
    draw_reference,
    random_start_ranges,
)
from envs.validation import is_positive_finite, is_positive_int

#: Normalisation bounds of (u, v, r), ours: u covers +-7.3 m/s (top speed at +-86 N), v and r
#: cover the steady full-rudder turn at full thrust (v ~ 0.37 m/s, r ~ -1.0 rad/s) twice over.
VELOCITY_BOUNDS = ((-8.0, 8.0), (-2.0, 2.0), (-2.0, 2.0))

#: The physical envelope: beyond it (or on a non-finite state) the episode terminates with
#: ``info["diverged"] = True``. Twice the top speed, ten times the fastest turn, 1 km off the path.
ENVELOPE_SPEED = 15.0  # m/s, bound on |u| and |v|
ENVELOPE_YAW_RATE = 10.0  # rad/s, bound on |r|
ENVELOPE_DISTANCE = 1000.0  # m, bound on |e|

#: What the policy may be given (``observation=``): the paper's eq. (11), or ours, the tracking frame.
OBSERVATIONS = ("paper", "tracking")
#: What ``step`` returns as its reward (``reward=``): the paper's eq. (15), or ours, -log(1 + cost_scale * cost).
REWARDS = ("paper", "log")
#: how the first action becomes the thrust: the paper's linear (the action is the thrust) or cubic (ours)
THRUST_MAPS = ("linear", "cubic")
#: Scales of the tracking observation (ours): u / 3 m/s, v / 1 m/s, r / 1 rad/s and the reference's
#: velocity / 2 m/s (RT1 starts at 2.36 m/s, RT2 moves at 0.8-1.3 m/s).
TRACKING_VELOCITY_SCALES = (3.0, 1.0, 1.0)
REFERENCE_SPEED_SCALE = 2.0
#: metres of averaged error (``integral_time``) that map to 1 in the tracking observation (ours)
INTEGRAL_SCALE = 1.0
#: ``trajectory="random"``: the normalisation box the paper's observation would need (it is refused there),
#: kept for rendering and for :meth:`RemusTrackingEnv.normalize_observation`: 2 m/s for 100 s from the origin.
RANDOM_POSITION_BOUNDS = ((-250.0, 250.0), (-250.0, 250.0))
#: ``trajectory="random"``: the env options that say which reference and start ``reset(seed=S)`` draws (ours). Two
#: controllers are compared on the same references only with the same ones (``python -m sb3_mpqdpg.evaluate`` gives
#: the classical controllers a saved agent's).
RANDOM_REFERENCE_OPTIONS = ("random_families", "random_min_radius", "random_radius_law", "random_start_heading")


def step_periods(info: dict[str, Any]) -> tuple[dict[str, Any], ...] | list[dict[str, Any]]:
    """The ``info`` of each control period a ``step`` advanced: ``info["periods"]`` where the env holds an action
    for several (``action_repeat > 1``), else ``(info,)``."""
    return info.get("periods", (info,))


def _clipped(values: list[float]) -> np.ndarray:
    """``values`` clipped to [-1, 1], then cast to float32 (clipped before the cast: a diverged state does not
    overflow float32): ``np.clip`` and ``astype``'s numbers, in plain floats, a few microseconds sooner a step."""
    return np.array([-1.0 if z < -1.0 else 1.0 if z > 1.0 else z for z in values], dtype=np.float32)


class RemusTrackingEnv(gym.Env):
    """Track a reference trajectory with the underactuated REMUS AUV (Sections II, III and V).

    - **Observation** (eq. 11): ``s_k = [x, y, psi, u, v, r, x_d(t_k), y_d(t_k), x_d(t_k+1), y_d(t_k+1)]``,
      each mapped linearly from its bounds (:attr:`obs_low`, :attr:`obs_high`) to [-1, 1] and clipped.
      psi is wrapped to [-pi, pi].
    - **Action**: ``[thrust (N), rudder (rad)]`` in physical units, Box ``[-86, -0.2374] .. [86, 0.2374]``
      by default; out-of-range values are saturated (eq. 4), non-finite ones raise ``ValueError``.
    - **Reward** (eq. 15): ``r_{k+1} = -(e_k' e_k + tau_k' H tau_k)`` with ``e_k`` the position error
      of the state the action was taken in and ``tau_k`` the saturated input.
    - **Episode**: ``episode_steps`` control periods of ``Ts`` (1000 x 0.1 s, the paper's 100 s),
      then ``truncated=True``. ``terminated=True`` only when the state leaves the physical envelope
      (``info["diverged"]``).

    ``info`` after ``step``: ``t`` and ``state`` (raw ``[x, y, psi, u, v, r]``) of the new state,
    ``eta`` and ``phi`` (its two halves), ``reference`` (``d(t)`` at the new state),
    ``tracking_error`` (``e_k``, the error the reward charged) and ``tracking_error_norm``,
    ``tau`` (the saturated input applied) and ``diverged``.

    :param trajectory: ``"RT1"``, ``"RT2"``, a callable ``d(t) -> [x_d, y_d]``, or ``"random"`` (ours,
        ``observation="tracking"`` only): a new reference drawn at every reset with ``self.np_random``
        (:func:`envs.trajectories.draw_reference`: circles and spirals of radius 8-25 m, sines and straight
        lines, 0.5-2 m/s, radius of curvature >= 8 m, any direction), the start ``d(0) +- 1 m`` with the
        heading within pi/4 of the reference's direction and the paper's (u, v, r) ranges.
    :param Ts: control period in seconds (the paper: 0.1).
    :param episode_steps: control periods per episode (the paper: 1000).
    :param H: control weight of eq. (15): a scalar ``h`` (``H = h I``) or a symmetric positive
        semi-definite 2x2 matrix (the paper: 0.001).
    :param thrust_bounds: ``(low, high)`` saturation of the thrust in N; the paper's (-86, 86)
        by default, ``(0.0, 86.0)`` for a forward-only propeller.
    :param max_rudder: rudder saturation in rad (the paper: 13.6 deg).
    :param initial_state_ranges: ranges of the uniform initial state, a mapping with any of the keys
        ``x, y, psi, u, v, r`` overriding the trajectory's defaults (the paper's for RT1 and RT2;
        for a custom trajectory, the start position is ``d(0) +- 1 m``).
    :param position_bounds: ``((x_min, x_max), (y_min, y_max))`` of the normalisation box;
        defaults per trajectory (custom: the reference's range plus 20 m on every side).
    :param integrator: ``"rk4"`` (default) or ``"euler"``; see :func:`envs.remus.integrate`.
    :param substeps: integration substeps per control period (default 2; ``integrator="euler"``
        with ``substeps=1`` is the paper's eq. 8-9).
    :param coefficients: the vehicle's :class:`~envs.remus.RemusCoefficients` (the paper's by default).
    :param observation: ``"paper"`` (eq. 11, the default) or ``"tracking"`` (ours; see below).
    :param lookahead: control periods ahead of t_k at which the tracking observation gives the
        reference (positive integers; default ``(1, 5, 10, 20, 30)``).
    :param position_scale: metres of position error that map to 1 in the tracking observation (default 5).
    :param reward: ``"paper"`` (eq. 15, the default) or ``"log"`` (ours): ``-log(1 + cost_scale * c_k)``
        with ``c_k = e_k' e_k + tau_k' H tau_k``, the paper's per-step cost.
    :param cost_scale: see ``reward="log"`` (default 1): costs above ``1 / cost_scale`` are compressed.
    :param precision_scale: ours, ``reward="log"`` only: add the bounded precision term
        ``-(1 - exp(-||e_k|| / precision_scale))`` (in (-1, 0], a slope of ``1 / precision_scale`` per metre at
        the path, where eq. (15)'s ``e_k' e_k`` has none) to the training reward, in metres (e.g. 0.5; None: off).
    :param precision_weight: ours, with ``precision_scale`` only: the precision term's weight (default 1), so
        ``-log(1 + cost_scale * c_k) - precision_weight * (1 - exp(-||e_k|| / precision_scale))``.
    :param fine_scale: ours, tracking observation only: also give the error now divided by ``fine_scale``
        metres (e.g. 0.5), for resolution near the path (None: off).
    :param integral_time: ours, tracking observation only: also give the exponential average of the error
        ``i_{k+1} = a i_k + (1 - a) (d(t_{k+1}) - p_{k+1})``, ``a = exp(-Ts / integral_time)``, ``i_0`` the
        error at reset, in the body frame over 1 m: integral action for a steady offset (None: off).
    :param random_families: ``trajectory="random"``: the families drawn from, any of
        ``("circle", "spiral", "sine", "line")`` (all by default).
    :param random_min_radius: ours, ``trajectory="random"``: the smallest radius of curvature of a drawn
        reference, in metres, from 6.5 (above the vehicle's 6.05 m steady full-rudder turn) to 24 (default 8).
    :param random_radius_law: ours, ``trajectory="random"``: how the circles' and spirals' radii are drawn in
        ``[random_min_radius, 25]`` m: ``"uniform"`` (default) or ``"curvature"`` (``1 / R`` uniform, so tight
        curves are drawn as often as wide ones).
    :param random_start_heading: ours, ``trajectory="random"``: the start's heading is drawn within this many
        radians of the drawn reference's direction at t = 0, in (0, pi] (default pi/4, the paper's range about
        RT1's; RT2's starts are up to 1.35 rad, 77.5 deg, off its direction).
    :param current: ours, an ocean current (:class:`envs.disturbances.OceanCurrent`, or a mapping of its
        fields, or a speed in m/s; None: still water, the paper's). With a current, the state's ``u`` and
        ``v`` are the velocities relative to the water and ``info["current"]`` the current's earth-frame
        velocity ``[V_x, V_y]`` over the step.
    :param coefficient_uncertainty: ours, ``k`` in [0, 1): at every reset the vehicle's hydrodynamic
        coefficients are each scaled by a factor drawn in ``[1 - k, 1 + k]``
        (:func:`envs.disturbances.perturb_coefficients`); ``coefficients`` stays the nominal model that
        controllers are given (0: off).
    :param plant_coefficients: ours, the vehicle's true coefficients where they differ from ``coefficients``
        (one fixed perturbed model; ``coefficient_uncertainty`` then perturbs these). None: the same.
    :param sensor_noise: ours, standard deviations of Gaussian noise on what controllers and the policy see,
        a mapping over ``x, y`` (m), ``psi`` (rad), ``u, v`` (m/s), ``r`` (rad/s)
        (:class:`envs.disturbances.SensorNoise`); the reward and ``info["state"]`` stay the true state and
        ``info["measured_state"]`` is what was measured (None: off).
    :param max_rudder_rate: ours, the rudder's rate limit in rad/s (None: off; 20 deg/s is ``0.349``).
    :param thrust_time_constant: ours, a first-order lag of the thrust, in s (None: off). With either,
        ``info["tau"]`` is the input the vehicle felt, which the reward charges (:class:`envs.disturbances.Actuators`).
    :param disturbance_probability: ours, in [0, 1]: the probability that an episode has the disturbances above;
        otherwise (drawn per reset, after the start) it runs in still water on the nominal plant with exact
        measurements and ideal actuators, and ``info["disturbed"]`` says which. A mixture for training under
        domain randomisation with still-water episodes in it (default 1: every episode, no draw).
    :param thrust_map: ours, how the first action becomes the thrust: ``"linear"`` (the paper's: the action
        is the thrust, the default) or ``"cubic"``: the action is a command ``c`` in the same bounds, saturated,
        and the thrust is ``b (c / b)^3`` with ``b`` the bound on ``c``'s side. The same thrust range, with the
        policy's resolution where the vehicle cruises (1-7 N of the 86 N) two to six times finer.
        ``info["tau"]`` and the reward hold the thrust; controllers that compute a thrust send
        :meth:`thrust_command` of it.
    :param action_repeat: ours, control periods each action is held for (default 1, the paper's: a new action every
        ``Ts``). With ``k > 1`` the policy decides every ``k Ts`` seconds and a ``step`` advances ``k`` periods
        (fewer at the episode's end or a divergence): its reward, ``paper_reward``, ``tracking_cost`` and
        ``effort_cost`` are the sums over those periods, ``info["periods"]`` holds each period's ``info``, and an
        episode has :attr:`decision_steps` steps. Totals stay eq. (15)'s over all ``episode_steps`` periods.
    :param residual: ours, a classical controller's name (``"los-pid"``, ``"nmpc"``, ... of
        :data:`envs.controllers.CONTROLLERS`) or None (off, the default): the action is then a correction to that
        controller's. In each control period the applied action is ``sat(u_c + residual_scale * a)``, ``u_c`` what
        the controller (built on this env, :func:`envs.controllers.make_controller`) sends at the measured state,
        ``a`` the action, in the same Box; ``a = 0`` is the controller itself. ``info["base_action"]`` is ``u_c``,
        and the observation ends with ``u_c`` over the action bounds (2 more values). A residual policy
        (Johannink et al., 2019; Silver et al., 2018) on top of a controller, ours.
    :param residual_scale: ``residual``'s gain on the action (default 1: the correction can span the whole Box).
    :param render_mode: ``"rgb_array"`` or ``"human"``.

    **Tracking observation** (``observation="tracking"``, ours; ``2 (1 + L) + 7`` values, L look-aheads,
    19 by default): with ``R(psi)`` the body-to-earth rotation and ``p = [x, y]``,
    ``[R(psi)' (d(t_k) - p), R(psi)' (d(t_{k+j}) - p) for j in lookahead] / position_scale``, the
    reference's velocity ``R(psi)' (d_{k+1} - d_k) / Ts / 2``, ``u / 3, v, r`` and
    ``cos, sin`` of ``psi - chi_d`` (``chi_d`` the reference's direction of travel), each clipped to
    [-1, 1]. No absolute position or heading: translating and rotating the whole scene (reference and
    vehicle) leaves it unchanged, so a policy does not depend on where the trajectory lies.

    **Reward bookkeeping**: whatever ``reward`` is, ``info`` after ``step`` has ``paper_reward`` (eq. 15),
    ``tracking_cost`` (``e_k' e_k``) and ``effort_cost`` (``tau_k' H tau_k``), so totals can always be
    reported in the paper's units.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["human", "rgb_array"], "render_fps": 10}
    # the paper's formulation, also for envs pickled before these options existed (a run's random_state.pkl)
    observation: str = "paper"
    reward_mode: str = "paper"
    lookahead: tuple[int, ...] = (1, 5, 10, 20, 30)
    position_scale: float = 5.0
    cost_scale: float = 1.0
    precision_scale: float | None = None
    precision_weight: float = 1.0
    fine_scale: float | None = None
    integral_time: float | None = None
    random_families: tuple[str, ...] = RANDOM_FAMILIES
    random_min_radius: float = RANDOM_MIN_RADIUS
    random_radius_law: str = RANDOM_RADIUS_LAW
    random_start_heading: float = RANDOM_START_HEADING
    thrust_map: str = "linear"
    action_repeat: int = 1
    residual: str | None = None
    residual_scale: float = 1.0
    _residual_controller: Any = None
    _base: np.ndarray | None = None  # the residual controller's action at the current state (cached)
    _random_reference: bool = False
    # disturbances (ours), off: also for envs pickled before they existed
    current: OceanCurrent | None = None
    coefficient_uncertainty: float = 0.0
    sensor_noise: SensorNoise | None = None
    _actuators: Actuators | None = None
    _plant: RemusCoefficients | None = None
    _current_state: tuple[float, ...] | None = None
    disturbance_probability: float = 1.0
    _disturbed: bool = True  # this episode's disturbances are on (disturbance_probability)

    def __init__(
        self,
        trajectory: str | Trajectory = "RT1",
        Ts: float = 0.1,
        episode_steps: int = 1000,
        H: float | np.ndarray = 0.001,
        thrust_bounds: tuple[float, float] = (-MAX_THRUST, MAX_THRUST),
        max_rudder: float = MAX_RUDDER,
        initial_state_ranges: Mapping[str, tuple[float, float]] | None = None,
        position_bounds: tuple[tuple[float, float], tuple[float, float]] | None = None,
        integrator: str = "rk4",
        substeps: int = 2,
        coefficients: RemusCoefficients | None = None,
        render_mode: str | None = None,
        observation: str = "paper",
        lookahead: tuple[int, ...] | list[int] = (1, 5, 10, 20, 30),
        position_scale: float = 5.0,
        reward: str = "paper",
        cost_scale: float = 1.0,
        precision_scale: float | None = None,
        precision_weight: float = 1.0,
        fine_scale: float | None = None,
        integral_time: float | None = None,
        random_families: tuple[str, ...] | list[str] = RANDOM_FAMILIES,
        random_min_radius: float = RANDOM_MIN_RADIUS,
        random_radius_law: str = RANDOM_RADIUS_LAW,
        random_start_heading: float = RANDOM_START_HEADING,
        current: OceanCurrent | Mapping[str, Any] | float | None = None,
        coefficient_uncertainty: float = 0.0,
        plant_coefficients: RemusCoefficients | None = None,
        sensor_noise: SensorNoise | Mapping[str, float] | None = None,
        max_rudder_rate: float | None = None,
        thrust_time_constant: float | None = None,
        thrust_map: str = "linear",
        disturbance_probability: float = 1.0,
        action_repeat: int = 1,
        residual: str | None = None,
        residual_scale: float = 1.0,
    ):
        super().__init__()
        self._init_kwargs = dict(
            trajectory=trajectory, Ts=Ts, episode_steps=episode_steps, H=H, thrust_bounds=thrust_bounds,
            max_rudder=max_rudder, initial_state_ranges=initial_state_ranges, position_bounds=position_bounds,
            integrator=integrator, substeps=substeps, coefficients=coefficients, render_mode=render_mode,
            observation=observation, lookahead=lookahead, position_scale=position_scale, reward=reward,
            cost_scale=cost_scale, precision_scale=precision_scale, precision_weight=precision_weight,
            fine_scale=fine_scale, integral_time=integral_time,
            random_families=random_families, random_min_radius=random_min_radius, random_radius_law=random_radius_law,
            random_start_heading=random_start_heading,
            current=current, coefficient_uncertainty=coefficient_uncertainty, plant_coefficients=plant_coefficients,
            sensor_noise=sensor_noise, max_rudder_rate=max_rudder_rate, thrust_time_constant=thrust_time_constant,
            thrust_map=thrust_map, disturbance_probability=disturbance_probability, action_repeat=action_repeat,
            residual=residual, residual_scale=residual_scale,
        )  # fmt: skip
        self._check_formulation(observation, lookahead, position_scale, reward, cost_scale)
        self._check_precision_channels(fine_scale, integral_time)
        self._check_precision_term(precision_scale, precision_weight)
        self.random_families = check_random_families(random_families)
        self.random_min_radius = check_random_min_radius(random_min_radius)
        self.random_radius_law = check_random_radius_law(random_radius_law)
        self.random_start_heading = check_random_start_heading(random_start_heading)
        self._random_reference = isinstance(trajectory, str) and trajectory == "random"
        if self._random_reference and self.observation != "tracking":
            raise ValueError(
                "trajectory='random' needs observation='tracking': the paper's observation (eq. 11) gives absolute "
                f"positions normalised over one trajectory's box, got observation={self.observation!r}"
            )
        if not (isinstance(Ts, (int, float)) and math.isfinite(Ts) and Ts > 0):
            raise ValueError(f"Ts must be a positive finite number of seconds, got {Ts!r}")
        if not (isinstance(episode_steps, (int, np.integer)) and episode_steps >= 1):
            raise ValueError(f"episode_steps must be an integer >= 1, got {episode_steps!r}")
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
        if not (isinstance(substeps, (int, np.integer)) and substeps >= 1):
            raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.Ts = float(Ts)
        # the error average's decay per control period (integral_time): exp(-Ts / integral_time)
        self._integral_decay = None if self.integral_time is None else math.exp(-self.Ts / self.integral_time)
        self.episode_steps = int(episode_steps)
        if not is_positive_int(action_repeat):
            raise ValueError(f"action_repeat must be an integer >= 1 (control periods per action), got {action_repeat!r}")
        self.action_repeat = int(action_repeat)
        self.integrator = integrator
        self.substeps = int(substeps)
        self.coefficients = coefficients if coefficients is not None else RemusCoefficients()
        self.render_mode = render_mode
        self.H = self._check_H(H)

        lo, hi = (float(b) for b in thrust_bounds)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi and hi > 0):
            raise ValueError(f"thrust_bounds must be finite (low, high) with low < high and high > 0, got {thrust_bounds!r}")
        if not (math.isfinite(max_rudder) and max_rudder > 0):
            raise ValueError(f"max_rudder must be a positive finite angle in radians, got {max_rudder!r}")
        self.action_space = spaces.Box(
            low=np.array([lo, -max_rudder], dtype=np.float32), high=np.array([hi, max_rudder], dtype=np.float32)
        )
        self._thrust_low, self._thrust_high, self._rudder_max = lo, hi, float(max_rudder)
        if thrust_map not in THRUST_MAPS:
            raise ValueError(f"thrust_map must be one of {THRUST_MAPS}, got {thrust_map!r}")
        self.thrust_map = thrust_map
        self._h = (float(self.H[0, 0]), float(self.H[0, 1]), float(self.H[1, 1]))
        self._set_disturbances(current, coefficient_uncertainty, plant_coefficients, sensor_noise, max_rudder_rate,
                               thrust_time_constant)  # fmt: skip
        self.disturbance_probability = check_probability(disturbance_probability)

        task = self._resolve_task(trajectory, initial_state_ranges, position_bounds)
        self.trajectory_name = trajectory if isinstance(trajectory, str) else getattr(trajectory, "__name__", "custom")
        self.initial_state_ranges = task.initial_state_ranges
        self._start_overrides = dict(initial_state_ranges or {})
        self.position_bounds = task.position_bounds
        self._set_reference(task.reference)

        (xl, xh), (yl, yh) = self.position_bounds
        vel = VELOCITY_BOUNDS
        self.obs_low = np.array([xl, yl, -math.pi, vel[0][0], vel[1][0], vel[2][0], xl, yl, xl, yl])
        self.obs_high = np.array([xh, yh, math.pi, vel[0][1], vel[1][1], vel[2][1], xh, yh, xh, yh])
        self._obs_affine = self._affine()  # normalize_observation's map, as floats
        n_obs = 10 if self.observation == "paper" else 2 * (1 + len(self.lookahead)) + 7
        if self.observation == "tracking":
            n_obs += 2 * (self.fine_scale is not None) + 2 * (self.integral_time is not None)
        self._set_residual(residual, residual_scale)
        n_obs += 2 * (self.residual is not None)
        self.observation_space = spaces.Box(-1.0, 1.0, shape=(n_obs,), dtype=np.float32)

        self._state: tuple[float, ...] = (0.0,) * 6
        self._measured: tuple[float, ...] = self._state
        self._k = 0
        self._path: list[tuple[float, float]] = []
        self._fig = None

    # ------------------------------------------------------------------ set-up helpers
    @staticmethod
    def _check_H(H: float | np.ndarray) -> np.ndarray:
        H = np.asarray(H, dtype=np.float64)
        if H.ndim == 0:
            H = float(H) * np.eye(2)
        if H.shape != (2, 2) or not np.all(np.isfinite(H)):
            raise ValueError(f"H must be a finite scalar or 2x2 matrix, got shape {H.shape}")
        if not np.allclose(H, H.T) or np.linalg.eigvalsh(H).min() < 0:
            raise ValueError("H must be symmetric positive semi-definite")
        return H

    def _check_formulation(self, observation, lookahead, position_scale, reward, cost_scale) -> None:
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation must be one of {OBSERVATIONS}, got {observation!r}")
        if reward not in REWARDS:
            raise ValueError(f"reward must be one of {REWARDS}, got {reward!r}")
        try:
            steps = tuple(lookahead)
        except TypeError:
            raise ValueError(
                f"lookahead must be a sequence of positive integers (control periods), got {lookahead!r}"
            ) from None
        if not steps or not all(is_positive_int(j) for j in steps):
            raise ValueError(
                f"lookahead must be a non-empty sequence of positive integers (control periods), got {lookahead!r}"
            )
        for name, value in (("position_scale", position_scale), ("cost_scale", cost_scale)):
            if not is_positive_finite(value):
                raise ValueError(f"{name} must be a positive finite number, got {value!r}")
        self.observation, self.reward_mode = observation, reward
        self.lookahead = tuple(int(j) for j in steps)
        self.position_scale, self.cost_scale = float(position_scale), float(cost_scale)

    def _check_precision_channels(self, fine_scale, integral_time) -> None:
        for name, value in (("fine_scale", fine_scale), ("integral_time", integral_time)):
            if value is not None and not is_positive_finite(value):
                raise ValueError(f"{name} must be None (off) or a positive finite number, got {value!r}")
            if value is not None and self.observation != "tracking":
                raise ValueError(f"{name} is a channel of observation='tracking', got observation={self.observation!r}")
        self.fine_scale = None if fine_scale is None else float(fine_scale)
        self.integral_time = None if integral_time is None else float(integral_time)
        self._integral = (0.0, 0.0)  # the error's exponential average, earth frame (integral_time)

    def _check_precision_term(self, precision_scale, precision_weight) -> None:
        if precision_scale is not None and not is_positive_finite(precision_scale):
            raise ValueError(
                f"precision_scale must be None (off) or a positive finite number of metres, got {precision_scale!r}"
            )
        if precision_scale is not None and self.reward_mode != "log":
            raise ValueError(f"precision_scale is a term of reward='log', got reward={self.reward_mode!r}")
        self.precision_scale = None if precision_scale is None else float(precision_scale)
        if not is_positive_finite(precision_weight):
            raise ValueError(f"precision_weight must be a positive finite number, got {precision_weight!r}")
        if precision_scale is None and precision_weight != 1.0:
            raise ValueError(f"precision_weight weighs the precision term: set precision_scale too, got "
                             f"precision_weight={precision_weight!r} with precision_scale=None")  # fmt: skip
        self.precision_weight = float(precision_weight)

    def _set_disturbances(self, current, coefficient_uncertainty, plant_coefficients, sensor_noise, max_rudder_rate,
                          thrust_time_constant) -> None:  # fmt: skip
        self.current = OceanCurrent.from_option(current)
        self.coefficient_uncertainty = check_uncertainty(coefficient_uncertainty)
        if plant_coefficients is not None and not isinstance(plant_coefficients, RemusCoefficients):
            raise ValueError(f"plant_coefficients must be None or a RemusCoefficients, got {plant_coefficients!r}")
        self._plant = plant_coefficients if plant_coefficients is not None else self.coefficients
        self.plant_coefficients = self._plant  # the vehicle's coefficients this episode (perturbed at reset)
        self._k_model = self._plant.scalar_constants
        self.sensor_noise = SensorNoise.from_option(sensor_noise)
        actuators = Actuators(max_rudder_rate, thrust_time_constant, self.Ts)
        self._actuators = actuators if actuators.active else None

    def _set_residual(self, residual, residual_scale) -> None:
        from envs.controllers import CONTROLLERS, make_controller  # the controllers are built on this env

        if residual is not None and residual not in CONTROLLERS:
            raise ValueError(f"residual must be None (off) or one of {sorted(CONTROLLERS)}, got {residual!r}")
        if not is_positive_finite(residual_scale):
            raise ValueError(f"residual_scale must be a positive finite number, got {residual_scale!r}")
        self.residual, self.residual_scale = residual, float(residual_scale)
        self._residual_controller = None if residual is None else make_controller(residual, self)
        self._base = None

    def _base_action(self) -> np.ndarray:
        """``residual``'s controller's action at the current (measured) state, computed once per state."""
        if self._base is None:
            action, _ = self._residual_controller.predict(np.zeros(2))
            self._base = np.asarray(action, dtype=np.float64)
        return self._base

    def _set_reference(self, reference: Trajectory) -> None:
        self.reference = reference
        # d_k for k = 0 .. episode_steps + 1 (+ the longest look-ahead): the observation at the last step needs d_{K+1}
        self._ref = self._tabulate(
            reference, self.episode_steps + 2 + (max(self.lookahead) if self.observation == "tracking" else 0)
        )
        self._ref_list = [tuple(d) for d in self._ref.tolist()]

    def _merge_start_ranges(self, ranges: InitialStateRanges, overrides: Mapping[str, tuple[float, float]]):
        unknown = set(overrides) - {"x", "y", "psi", "u", "v", "r"}
        if unknown:
            raise ValueError(f"initial_state_ranges has unknown keys {sorted(unknown)}; use x, y, psi, u, v, r")
        merged = {name: getattr(ranges, name) for name in ("x", "y", "psi", "u", "v", "r")}
        merged.update({k: tuple(float(b) for b in v) for k, v in overrides.items()})
        return InitialStateRanges(**merged)

    def _tabulate(self, reference: Trajectory, n: int) -> np.ndarray:
        table = np.empty((n, 2))
        for k in range(n):
            t = k * self.Ts
            try:
                d = np.asarray(reference(t), dtype=np.float64)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"trajectory(t) must return a position [x_d, y_d]; at t={t} it raised {exc!r}") from exc
            if d.shape != (2,):
                raise ValueError(f"trajectory(t) must return shape (2,) ([x_d, y_d]); at t={t} it returned shape {d.shape}")
            if not np.all(np.isfinite(d)):
                raise ValueError(f"trajectory(t) must be finite; at t={t} it returned {d}")
            table[k] = d
        return table

    def _resolve_task(self, trajectory, initial_state_ranges, position_bounds) -> TrackingTask:
        if isinstance(trajectory, str) and trajectory == "random":  # redrawn at every reset; this one until then
            reference = draw_reference(
                np.random.default_rng(0),
                self.episode_steps * self.Ts,
                self.random_families,
                self.random_min_radius,
                self.random_radius_law,
            )
            ranges, bounds = random_start_ranges(reference, self.Ts, self.random_start_heading), RANDOM_POSITION_BOUNDS
        elif isinstance(trajectory, str):
            if trajectory not in PAPER_TASKS:
                raise ValueError(
                    f"trajectory must be one of {sorted(PAPER_TASKS)}, 'random' or a callable d(t), got {trajectory!r}"
                )
            task = PAPER_TASKS[trajectory]
            reference, ranges, bounds = task.reference, task.initial_state_ranges, task.position_bounds
        elif callable(trajectory):
            reference = trajectory
            d = self._tabulate(reference, self.episode_steps + 2)
            x0, y0 = d[0]
            ranges = InitialStateRanges(x=(x0 - 1.0, x0 + 1.0), y=(y0 - 1.0, y0 + 1.0))
            lo, hi = d.min(axis=0) - 20.0, d.max(axis=0) + 20.0
            bounds = ((float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1])))
        else:
            raise ValueError(f"trajectory must be 'RT1', 'RT2', 'random' or a callable d(t), got {trajectory!r}")
        if initial_state_ranges is not None:
            ranges = self._merge_start_ranges(ranges, initial_state_ranges)
        if position_bounds is not None:
            try:
                (xl, xh), (yl, yh) = ((float(a), float(b)) for a, b in position_bounds)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"position_bounds must be ((x_min, x_max), (y_min, y_max)), got {position_bounds!r}") from exc
            if not all(math.isfinite(b) for b in (xl, xh, yl, yh)) or xl >= xh or yl >= yh:
                raise ValueError(f"position_bounds must be finite with min < max, got {position_bounds!r}")
            bounds = ((xl, xh), (yl, yh))
        return TrackingTask(reference, ranges, bounds)

    # ------------------------------------------------------------------ public helpers
    def spawn(self, **overrides: Any) -> RemusTrackingEnv:
        """A new env with this one's constructor arguments, some replaced (e.g. ``episode_steps=200``)."""
        return RemusTrackingEnv(**{**self._init_kwargs, **overrides})

    @property
    def decision_steps(self) -> int:
        """Steps (actions) in an episode that does not diverge: ``episode_steps / action_repeat``, rounded up."""
        return -(-self.episode_steps // self.action_repeat)

    @property
    def time(self) -> float:
        """Time of the current state in seconds."""
        return self._k * self.Ts

    @property
    def state(self) -> np.ndarray:
        """The raw current state ``[x, y, psi, u, v, r]`` (a copy): the truth, which the reward charges."""
        return np.array(self._state)

    @property
    def measured_state(self) -> np.ndarray:
        """What controllers and the policy see of the state (a copy): :attr:`state` plus ``sensor_noise``."""
        return np.array(self._measured)

    def __setstate__(self, state: dict) -> None:  # an env pickled before sensor noise existed measured its state
        self.__dict__.update(state)
        self.__dict__.setdefault("_measured", self.__dict__.get("_state", (0.0,) * 6))
        if "obs_low" in self.__dict__:  # and one pickled before the observation's affine map was kept as floats
            self.__dict__.setdefault("_obs_affine", self._affine())

    def _affine(self) -> tuple[tuple[float, float], ...]:
        """The paper observation's (centre, half range) per component, as floats (normalize_observation)."""
        centre, half = 0.5 * (self.obs_high + self.obs_low), 0.5 * (self.obs_high - self.obs_low)
        return tuple(zip(centre.tolist(), half.tolist(), strict=True))

    def thrust_command(self, thrust: float | np.ndarray) -> float | np.ndarray:
        """The first action that gives ``thrust`` (N, within the bounds): the thrust itself, or under
        ``thrust_map="cubic"`` the command ``c = cbrt(thrust b^2)``, ``b`` the bound on its side."""
        if self.thrust_map == "linear":
            return thrust
        bound = np.where(np.asarray(thrust) >= 0.0, self._thrust_high, -self._thrust_low)
        command = np.cbrt(thrust * bound * bound)
        return float(command) if np.ndim(command) == 0 else command

    def reference_position(self, t: float) -> np.ndarray:
        """The reference ``d(t)`` (for controllers that need it beyond the observation)."""
        return np.asarray(self.reference(t), dtype=np.float64)

    def normalize_observation(self, raw: np.ndarray) -> np.ndarray:
        """Map a raw state vector (eq. 11 layout) to the [-1, 1] observation, clipping outside the bounds."""
        pairs = zip(raw, self._obs_affine, strict=True)
        return _clipped([(float(value) - centre) / half for value, (centre, half) in pairs])

    def _observation(self) -> np.ndarray:
        k = self._k
        if self.observation == "tracking":
            obs = self._tracking_observation(k)
        else:
            obs = self.normalize_observation((*self._measured, *self._ref_list[k], *self._ref_list[k + 1]))
        if self.residual is None:
            return obs
        thrust, rudder = self._base_action().tolist()  # the controller's action over the bounds
        lo, hi = self._thrust_low, self._thrust_high
        return np.concatenate([obs, _clipped([(2.0 * thrust - (hi + lo)) / (hi - lo), rudder / self._rudder_max])])

    def mirror_signs(self) -> tuple[np.ndarray, np.ndarray]:
        """The task's port-starboard symmetry as sign flips of the observation and the action (ours).

        Mirroring the whole scene (vehicle and reference) across a line of the earth frame maps the
        vehicle's ``(v, r, rudder)`` to ``(-v, -r, -rudder)`` and leaves ``(u, thrust)``; eq. (1)-(2) are odd in
        ``(v, r, rudder)`` for sway and yaw and even for surge (Appendix A), so the mirrored trajectory is the
        vehicle's too, eq. (15) charges it the same and every tracking-observation value either keeps its sign
        (body-frame x components, ``u``, ``cos``) or changes it (body-frame y components, ``v``, ``r``, ``sin``).
        ``obs * obs_signs`` and ``action * action_signs`` (actions in [-1, 1]) are then the observation and the
        action of the mirrored scene, and the transition they make is one of this env's with the same reward:
        an off-policy learner may train on both (:class:`sb3_mpqdpg.common.symmetry.MirroredReplayBuffer`).

        Only for ``observation="tracking"`` (the paper's observation gives absolute positions over one
        trajectory's box, which the mirror does not keep) and without a current (its direction is not in the
        observation); a ``ValueError`` otherwise.
        """
        if self.observation != "tracking":
            raise ValueError(f"mirror_signs needs observation='tracking', got observation={self.observation!r}")
        if self.current is not None:
            raise ValueError("mirror_signs needs still water: a current's direction is not in the observation")
        xy = [1.0, -1.0]  # a body-frame vector: x kept, y mirrored
        signs = xy * (1 + len(self.lookahead))
        signs += xy * ((self.fine_scale is not None) + (self.integral_time is not None))
        signs += [*xy, 1.0, -1.0, -1.0, 1.0, -1.0]  # reference velocity; u, v, r; cos, sin of psi - chi_d
        signs += [1.0, -1.0] * (self.residual is not None)  # the controller's thrust and rudder
        return np.array(signs, dtype=np.float32), np.array([1.0, -1.0], dtype=np.float32)

    def _tracking_observation(self, k: int) -> np.ndarray:
        x, y, psi, u, v, r = self._measured
        c, s = math.cos(psi), math.sin(psi)

        def body(ex: float, ey: float, scale: float) -> list[float]:  # R(psi)' [ex, ey] / scale
            return [(c * ex + s * ey) / scale, (-s * ex + c * ey) / scale]

        ref = self._ref_list
        now = body(ref[k][0] - x, ref[k][1] - y, 1.0)  # R(psi)' (d(t_k) - p), in metres
        obs = [now[0] / self.position_scale, now[1] / self.position_scale]
        for j in self.lookahead:  # R(psi)' (d(t_{k+j}) - p)
            obs += body(ref[k + j][0] - x, ref[k + j][1] - y, self.position_scale)
        if self.fine_scale is not None:  # the error now again, at a finer scale: resolution near the path
            obs += [now[0] / self.fine_scale, now[1] / self.fine_scale]
        if self.integral_time is not None:  # the error's average over ~integral_time
            obs += body(*self._integral, INTEGRAL_SCALE)
        vx, vy = (ref[k + 1][0] - ref[k][0]) / self.Ts, (ref[k + 1][1] - ref[k][1]) / self.Ts
        obs += body(vx, vy, REFERENCE_SPEED_SCALE)
        su, sv, sr = TRACKING_VELOCITY_SCALES
        relative = psi - math.atan2(vy, vx) if vx or vy else 0.0
        obs += [u / su, v / sv, r / sr, math.cos(relative), math.sin(relative)]
        return _clipped(obs)

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode at t = 0.

        The initial state is uniform over :attr:`initial_state_ranges` (drawn with
        ``self.np_random``); ``options={"eta": [x, y, psi], "phi": [u, v, r]}`` fixes either half.
        With ``trajectory="random"`` the reference is drawn first, then the start around it.
        """
        super().reset(seed=seed)
        if self._random_reference:  # a new reference, then the start around it, both from self.np_random
            self._set_reference(
                draw_reference(
                    self.np_random,
                    self.episode_steps * self.Ts,
                    self.random_families,
                    self.random_min_radius,
                    self.random_radius_law,
                )
            )
            self.initial_state_ranges = self._merge_start_ranges(
                random_start_ranges(self.reference, self.Ts, self.random_start_heading), self._start_overrides
            )
        ranges = self.initial_state_ranges
        state = self.np_random.uniform(ranges.low, ranges.high)
        options = options or {}
        unknown = set(options) - {"eta", "phi"}
        if unknown:
            raise ValueError(f"reset options has unknown keys {sorted(unknown)}; use 'eta' and/or 'phi'")
        for key, sl in (("eta", slice(0, 3)), ("phi", slice(3, 6))):
            if key in options:
                value = np.asarray(options[key], dtype=np.float64)
                if value.shape != (3,) or not np.all(np.isfinite(value)):
                    raise ValueError(f"reset option {key!r} must be 3 finite numbers, got {options[key]!r}")
                state[sl] = value
        state[2] = wrap_angle(state[2])
        self._state = tuple(float(s) for s in state)
        self._k = 0
        self._base = None
        self._reset_disturbances()
        self._path = [(self._state[0], self._state[1])]
        self._integral = (float(self._ref[0][0] - self._measured[0]), float(self._ref[0][1] - self._measured[1]))
        error = np.array(self._state[:2]) - self._ref[0]
        info = {
            "t": 0.0,
            "state": np.array(self._state),
            "reference": self._ref[0].copy(),
            "tracking_error": error,
            "tracking_error_norm": float(np.hypot(*error)),
            "diverged": False,
        }
        if self.disturbance_probability < 1.0:
            info["disturbed"] = self._disturbed
        if self.render_mode == "human":
            self.render()
        return self._observation(), info

    def _reset_disturbances(self) -> None:
        """The episode's disturbances, drawn from ``self.np_random`` after the start (which they do not change)."""
        if self.disturbance_probability < 1.0:
            self._disturbed = bool(self.np_random.random() < self.disturbance_probability)
        disturbed = self._disturbed
        if self.coefficient_uncertainty > 0 and disturbed:
            self.plant_coefficients = perturb_coefficients(self._plant, self.coefficient_uncertainty, self.np_random)
        else:
            self.plant_coefficients = self._plant if disturbed else self.coefficients
        self._k_model = self.plant_coefficients.scalar_constants
        self._current_state = None
        if self.current is not None and disturbed:
            mean_speed, mean_direction, speed, direction = self.current.draw(self.np_random)
            self._current_state = (mean_speed, mean_direction, speed, direction)
        if self._actuators is not None:
            self._actuators.reset()
        self._measure()

    def _measure(self) -> None:
        noise = self.sensor_noise if self._disturbed else None
        self._measured = self._state if noise is None else noise.measure(self._state, self.np_random)

    def step(self, action):
        action = np.asarray(action, dtype=np.float64).reshape(-1)
        if action.shape != (2,):
            raise ValueError(f"action must hold 2 values [thrust N, rudder rad], got shape {action.shape}")
        thrust, rudder = float(action[0]), float(action[1])
        if not (math.isfinite(thrust) and math.isfinite(rudder)):
            raise ValueError(f"action must be finite, got {action}")
        if self.action_repeat == 1:
            return self._period(thrust, rudder)
        total, periods = 0.0, []
        for _ in range(self.action_repeat):  # the action held (action_repeat): the periods' rewards and costs summed
            obs, reward, terminated, truncated, info = self._period(thrust, rudder)
            total += reward
            periods.append(info)
            if terminated or truncated:
                break
        info = {**info, "periods": periods}
        for key in ("paper_reward", "tracking_cost", "effort_cost"):
            info[key] = sum(period[key] for period in periods)
        return obs, total, terminated, truncated, info

    def training_reward(self, tracking_cost: float, effort_cost: float) -> float:
        """The reward ``step`` returns for one control period whose eq. (15) parts are ``e_k' e_k`` (``tracking_cost``)
        and ``tau_k' H tau_k`` (``effort_cost``): eq. (15) itself with ``reward="paper"``, else the log cost and,
        with ``precision_scale``, the precision term (ours). Scores any controller's episode as this env trains."""
        if self.reward_mode == "paper":
            return -(tracking_cost + effort_cost)
        reward = -math.log1p(self.cost_scale * (tracking_cost + effort_cost))
        if self.precision_scale is not None:  # the bounded precision term (ours), steepest at the path
            reward -= self.precision_weight * (1.0 - math.exp(-math.sqrt(tracking_cost) / self.precision_scale))
        return reward

    def _period(self, thrust: float, rudder: float):
        """One control period of ``Ts`` under the (finite) action ``[thrust, rudder]``: ``step``'s five values."""
        base = None
        if self.residual is not None:  # the action corrects the controller's (residual)
            base = self._base_action()
            thrust = float(base[0]) + self.residual_scale * thrust
            rudder = float(base[1]) + self.residual_scale * rudder
        # sat(), eq. (4)
        thrust = min(max(thrust, self._thrust_low), self._thrust_high)
        if self.thrust_map == "cubic":  # the saturated command c to b (c / b)^3, b the bound on c's side
            bound = self._thrust_high if thrust >= 0.0 else -self._thrust_low
            thrust = thrust * thrust * thrust / (bound * bound)
        rudder = min(max(rudder, -self._rudder_max), self._rudder_max)
        if self._actuators is not None and self._disturbed:  # rate limit, lag: what the vehicle feels
            thrust, rudder = self._actuators.apply(thrust, rudder)
        k = self._k
        x, y, psi, u, v, r = self._state
        xd, yd = self._ref_list[k]
        ex, ey = x - xd, y - yd
        h11, h12, h22 = self._h
        tracking_cost = ex * ex + ey * ey
        effort_cost = h11 * thrust * thrust + 2.0 * h12 * thrust * rudder + h22 * rudder * rudder
        paper_reward = -(tracking_cost + effort_cost)  # eq. (15)
        reward = self.training_reward(tracking_cost, effort_cost)

        new = integrate_unchecked(x, y, psi, u, v, r, thrust, rudder, self.Ts, self._k_model, self.integrator, self.substeps)
        current = self._current_state
        if current is not None:  # eq. (1) with the water's velocity added; u, v are relative to the water
            vcx, vcy = OceanCurrent.velocity(current[2], current[3])
            new = (new[0] + vcx * self.Ts, new[1] + vcy * self.Ts, *new[2:])
            speed, direction = self.current.advance(current[:2], current[2], current[3], self.Ts, self.np_random)
            self._current_state = (current[0], current[1], speed, direction)
        self._k = k + 1
        xd, yd = self._ref_list[k + 1]
        dx, dy = new[0] - xd, new[1] - yd
        finite = all(map(math.isfinite, new))
        diverged = not (
            finite
            and abs(new[3]) <= ENVELOPE_SPEED
            and abs(new[4]) <= ENVELOPE_SPEED
            and abs(new[5]) <= ENVELOPE_YAW_RATE
            and dx * dx + dy * dy <= ENVELOPE_DISTANCE**2
        )
        if finite:  # a non-finite state is never shown: the last finite one stays
            self._state = (new[0], new[1], wrap_angle(new[2]), new[3], new[4], new[5])
        self._base = None
        self._measure()
        if self.integral_time is not None:
            a = self._integral_decay
            ix, iy = self._integral
            self._integral = (a * ix + (1.0 - a) * (xd - self._measured[0]), a * iy + (1.0 - a) * (yd - self._measured[1]))
        self._path.append((self._state[0], self._state[1]))
        state = np.array(self._state)
        info = {
            "t": self._k * self.Ts,
            "state": state,
            "eta": state[:3],
            "phi": state[3:],
            "reference": np.array((xd, yd)),
            "tracking_error": np.array((ex, ey)),
            "tracking_error_norm": math.hypot(ex, ey),
            "tau": np.array((thrust, rudder)),
            "paper_reward": paper_reward,
            "tracking_cost": tracking_cost,
            "effort_cost": effort_cost,
            "diverged": diverged,
        }
        if self.sensor_noise is not None:
            info["measured_state"] = np.array(self._measured)
        if self.disturbance_probability < 1.0:
            info["disturbed"] = self._disturbed
        if current is not None:
            info["current"] = np.array((vcx, vcy))
        if base is not None:
            info["base_action"] = base.copy()
        truncated = self._k >= self.episode_steps and not diverged
        if self.render_mode == "human":
            self.render()
        return self._observation(), reward, diverged, truncated, info

    # ------------------------------------------------------------------ rendering
    def _draw(self, fig) -> None:
        fig.clear()
        ax = fig.add_subplot(1, 1, 1)
        ref = self._ref[: self.episode_steps + 1]
        ax.plot(ref[:, 0], ref[:, 1], "k--", lw=1, label="reference")
        path = np.array(self._path)
        ax.plot(path[:, 0], path[:, 1], "C0", lw=1.5, label="REMUS")
        ax.plot(*self._ref[self._k], "kx")
        ax.plot(*path[-1], "C0o")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{self.trajectory_name}, t = {self.time:.1f} s")
        ax.legend(loc="upper right")

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        if self.render_mode == "rgb_array":
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            if self._fig is None:
                self._fig = Figure(figsize=(5, 5), dpi=80)
                FigureCanvasAgg(self._fig)
            self._draw(self._fig)
            self._fig.canvas.draw()
            return np.asarray(self._fig.canvas.buffer_rgba())[..., :3].copy()
        import matplotlib.pyplot as plt

        if self._fig is None:
            plt.ion()
            self._fig = plt.figure(figsize=(6, 6))
        self._draw(self._fig)
        self._fig.canvas.draw_idle()
        plt.pause(1.0 / self.metadata["render_fps"])
        return None

    def close(self) -> None:
        if self._fig is not None and self.render_mode == "human":
            import matplotlib.pyplot as plt

            plt.close(self._fig)
        self._fig = None


def random_reference_options(env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """The :data:`RANDOM_REFERENCE_OPTIONS` of ``env_kwargs``, the env's defaults (its class attributes) for those it
    does not set (``random_families`` as a tuple), so that two sets of options compare equal when they draw the same
    references."""
    options = {name: env_kwargs.get(name, getattr(RemusTrackingEnv, name)) for name in RANDOM_REFERENCE_OPTIONS}
    options["random_families"] = tuple(options["random_families"])
    return options
