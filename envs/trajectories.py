"""Reference trajectories of Section V and the paper's per-trajectory task settings.

A reference trajectory is any callable ``d(t) -> [x_d, y_d]`` (metres, time in seconds).
No Gymnasium in here: controllers and analysis code use these directly.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from envs.validation import is_number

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


# ---------------------------------------------------------------------- random references (ours)
#: The families ``draw_reference`` draws from (``RemusTrackingEnv(trajectory="random")``).
RANDOM_FAMILIES = ("circle", "spiral", "sine", "line")
#: Speed along every drawn reference, m/s (the vehicle's top speed is ~7.3 m/s at full thrust).
RANDOM_SPEED_RANGE = (0.5, 2.0)
#: Smallest radius of curvature of a drawn reference by default, m: the vehicle's steady full-rudder turn is
#: 6.05 m (``envs.controllers.steady_turn_radius``).
RANDOM_MIN_RADIUS = 8.0
#: The least ``min_radius`` a draw takes, m: above the vehicle's steady full-rudder turn (6.05 m), so every drawn
#: reference stays one the vehicle can follow (RT1 ends at 5 m, RT2's crests are 4.05 m).
RANDOM_MIN_RADIUS_FLOOR = 6.5
#: Largest radius of the circles and spirals, m.
RANDOM_MAX_RADIUS = 25.0
#: Half-width of the start's heading range about a drawn reference's direction at t = 0, rad, by default: the
#: paper's [pi/4, 3pi/4] about RT1's pi/2. RT2's starts, the same range about a sine that sets off at 57.5 deg,
#: are up to 77.5 deg off its direction.
RANDOM_START_HEADING = math.pi / 4
#: How the circles' and spirals' radii are drawn in [min_radius, RANDOM_MAX_RADIUS]: ``"uniform"`` (the default) or
#: ``"curvature"`` (ours: 1 / R uniform, so tight curves come as often as wide ones).
RANDOM_RADIUS_LAWS = ("uniform", "curvature")
#: The default of :data:`RANDOM_RADIUS_LAWS`.
RANDOM_RADIUS_LAW = RANDOM_RADIUS_LAWS[0]


@dataclass(frozen=True)
class RandomReference:
    """A drawn reference ``d(t)``: a ``family`` shape in its own frame (from the origin towards +x),
    rotated by ``heading`` (rad). Picklable, so an env holding one can be checkpointed.

    - ``line``: ``(U t, 0)``, ``params = (U,)``;
    - ``circle``: radius ``R`` at speed ``U``, turning left (``s = 1``) or right (``s = -1``),
      ``(R sin(w t), s R (1 - cos(w t)))`` with ``w = U / R``; ``params = (R, U, s)``;
    - ``spiral``: radius going linearly from ``R0`` to ``R1`` over ``duration`` s at angular rate ``w``
      (RT1 is one, from 15 m to 5 m at pi/20 rad/s), ``c + R(t) (sin(w t), -s cos(w t))`` with
      ``c = (0, s R0)``; ``params = (R0, R1, w, s, duration)``;
    - ``sine``: ``(U t, A sin(2 pi t / P))`` (RT2 is one, U = 0.8, A = 10, P = 50); ``params = (U, A, P)``.
    """

    family: str
    params: tuple[float, ...]
    heading: float = 0.0

    def _local(self, t: float) -> tuple[float, float]:
        p = self.params
        if self.family == "line":
            return p[0] * t, 0.0
        if self.family == "circle":
            radius, speed, turn = p
            w = speed / radius
            return radius * math.sin(w * t), turn * radius * (1.0 - math.cos(w * t))
        if self.family == "spiral":
            r0, r1, w, turn, duration = p
            radius = r0 + (r1 - r0) * t / duration
            return radius * math.sin(w * t), turn * (r0 - radius * math.cos(w * t))
        speed, amplitude, period = p  # sine
        return speed * t, amplitude * math.sin(2.0 * math.pi * t / period)

    def __call__(self, t: float) -> np.ndarray:
        x, y = self._local(t)
        c, s = math.cos(self.heading), math.sin(self.heading)
        return np.array([c * x - s * y, s * x + c * y])


def check_random_families(families) -> tuple[str, ...]:
    """``families`` as a tuple of known names, or ``ValueError`` naming the argument and the allowed values."""
    try:
        names = tuple(families)
    except TypeError:
        names = ()
    if isinstance(families, str) or not names or any(f not in RANDOM_FAMILIES for f in names):
        raise ValueError(f"random_families must be a non-empty sequence of {RANDOM_FAMILIES}, got {families!r}")
    return names


def check_random_min_radius(min_radius) -> float:
    """``min_radius`` as a float in [:data:`RANDOM_MIN_RADIUS_FLOOR`, :data:`RANDOM_MAX_RADIUS` - 1], or
    ``ValueError`` naming the argument and the allowed range."""
    hi = RANDOM_MAX_RADIUS - 1.0
    if not (is_number(min_radius) and RANDOM_MIN_RADIUS_FLOOR <= float(min_radius) <= hi):
        raise ValueError(
            f"random_min_radius must be a number of metres in [{RANDOM_MIN_RADIUS_FLOOR}, {hi}], got {min_radius!r}"
        )
    return float(min_radius)


def check_random_radius_law(law) -> str:
    """``law`` if it is one of :data:`RANDOM_RADIUS_LAWS`, else ``ValueError`` naming the argument and the values."""
    if not isinstance(law, str) or law not in RANDOM_RADIUS_LAWS:
        raise ValueError(f"random_radius_law must be one of {RANDOM_RADIUS_LAWS}, got {law!r}")
    return law


def _draw_radii(rng: np.random.Generator, low: float, law: str, size: int | None = None):
    """Radii in [low, RANDOM_MAX_RADIUS]: uniform, or with their curvature 1 / R uniform (``law="curvature"``)."""
    if law == "curvature":
        return 1.0 / rng.uniform(1.0 / RANDOM_MAX_RADIUS, 1.0 / low, size=size)
    return rng.uniform(low, RANDOM_MAX_RADIUS, size=size)


def draw_reference(
    rng: np.random.Generator,
    duration: float,
    families: tuple[str, ...] = RANDOM_FAMILIES,
    min_radius: float = RANDOM_MIN_RADIUS,
    radius_law: str = RANDOM_RADIUS_LAW,
) -> RandomReference:
    """Draw a feasible reference for an episode of ``duration`` seconds (ours).

    The family is uniform over ``families``; its shape is drawn so that the speed along it stays in
    :data:`RANDOM_SPEED_RANGE` and its radius of curvature at or above ``min_radius`` (m, at least
    :data:`RANDOM_MIN_RADIUS_FLOOR`) over the whole episode, and its direction uniform in [-pi, pi).
    It starts at the origin. ``radius_law`` (:data:`RANDOM_RADIUS_LAWS`) is how the circles' and spirals'
    radii are drawn; a sine's amplitude is uniform, so its curvature at the crests already is.
    """
    families = check_random_families(families)
    min_radius = check_random_min_radius(min_radius)
    radius_law = check_random_radius_law(radius_law)
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be a positive number of seconds, got {duration!r}")
    v_lo, v_hi = RANDOM_SPEED_RANGE
    family = families[int(rng.integers(len(families)))]
    turn = float(rng.choice((-1.0, 1.0)))
    if family == "line":
        params: tuple[float, ...] = (float(rng.uniform(v_lo, v_hi)),)
    elif family == "circle":
        params = (float(_draw_radii(rng, min_radius, radius_law)), float(rng.uniform(v_lo, v_hi)), turn)
    elif family == "spiral":
        # 1 m to spare: a shrinking spiral curves tighter than its radius (8.6 m at R = 9 m at the most)
        r0, r1 = (float(r) for r in _draw_radii(rng, min_radius + 1.0, radius_law, size=2))
        r1 = min(max(r1, r0 - 0.2 * duration), r0 + 0.2 * duration)  # |dR/dt| <= 0.2 m/s (RT1: 0.1 m/s)
        # speed^2 = (R w)^2 + dR/dt^2: v_lo <= min(R) w and (max(R) w)^2 + dR/dt^2 <= v_hi^2
        # (possible since RANDOM_MAX_RADIUS / (RANDOM_MIN_RADIUS_FLOOR + 1) < v_hi / v_lo with room for dR/dt)
        rate = (r1 - r0) / duration
        w = float(rng.uniform(v_lo / min(r0, r1), math.sqrt(v_hi**2 - rate**2) / max(r0, r1)))
        params = (r0, r1, w, turn, float(duration))
    else:  # sine: speed <= sqrt(U^2 + (A k)^2) <= v_hi and radius at the crests U^2 / (A k^2) >= min_radius
        speed = float(rng.uniform(v_lo, 0.75 * v_hi))
        period = float(rng.uniform(20.0, 60.0))
        k = 2.0 * math.pi / period
        a_max = min(math.sqrt(v_hi**2 - speed**2) / k, speed**2 / (min_radius * k * k))
        params = (speed, float(rng.uniform(0.0, a_max)), period)
    return RandomReference(family, params, float(rng.uniform(-math.pi, math.pi)))


def check_random_start_heading(heading) -> float:
    """``heading`` as a float in (0, pi] (radians), or ``ValueError`` naming the argument and the range."""
    if not (is_number(heading) and 0.0 < float(heading) <= math.pi):
        raise ValueError(f"random_start_heading must be a number of radians in (0, pi], got {heading!r}")
    return float(heading)


def random_start_ranges(reference: Trajectory, dt: float = 0.1, heading: float = RANDOM_START_HEADING) -> InitialStateRanges:
    """The paper's start offsets around a drawn reference: position ``d(0) +- 1 m``, heading within ``heading``
    (rad; pi/4 by default, the paper's [pi/4, 3pi/4] about RT1's pi/2) of the reference's direction at t = 0,
    and its (u, v, r) ranges."""
    heading = check_random_start_heading(heading)
    d0, d1 = np.asarray(reference(0.0), dtype=np.float64), np.asarray(reference(dt), dtype=np.float64)
    chi = math.atan2(d1[1] - d0[1], d1[0] - d0[0])
    return InitialStateRanges(x=(d0[0] - 1.0, d0[0] + 1.0), y=(d0[1] - 1.0, d0[1] + 1.0), psi=(chi - heading, chi + heading))
