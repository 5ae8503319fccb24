"""What the paper's still-water, exact-model task leaves out (ours, every one off by default).

- :class:`OceanCurrent`: a current in the earth frame, constant or slowly varying (first-order Gauss-Markov
  speed and direction, Fossen 2011, Sec. 8.3). It enters the vehicle model through the relative velocity:
  the hydrodynamics of eq. (2) act on the velocity relative to the water ``nu_r = [u_r, v_r, r]``, the
  kinematics of eq. (1) move the vehicle at ``J(psi) nu_r + [V_x, V_y, 0]``.
- :func:`perturb_coefficients`: model uncertainty, every hydrodynamic coefficient of Appendix A scaled by
  its own factor drawn in ``[1 - k, 1 + k]``.
- :class:`SensorNoise`: white Gaussian noise on what a controller measures (position, heading, velocities).
- :class:`Actuators`: a rudder rate limit and a first-order thruster lag between the command and the
  input the vehicle feels.

Nothing here knows Gymnasium: :class:`envs.remus_tracking.RemusTrackingEnv` composes these, drawing every
random number from its ``np_random`` after the episode's start, so a seeded episode is reproducible and the
starts are the same with and without disturbances.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

import numpy as np

from envs.remus import RemusCoefficients, wrap_angle
from envs.validation import is_finite_number, is_number

CURRENT_MODELS = ("constant", "gauss-markov")
#: The coefficients of Appendix A that model the water (all but the rigid body's m, xg and Izz).
HYDRODYNAMIC_COEFFICIENTS = tuple(f.name for f in fields(RemusCoefficients) if f.name[0] in "XYN")
#: The env options (:class:`envs.remus_tracking.RemusTrackingEnv` keywords) that disturb the task rather than
#: formulate it, each off: ``env.spawn(**NOMINAL)`` is the same task without its disturbances.
NOMINAL = {"current": None, "coefficient_uncertainty": 0.0, "plant_coefficients": None, "sensor_noise": None,
           "max_rudder_rate": None, "thrust_time_constant": None, "disturbance_probability": 1.0}  # fmt: skip
#: Their names: an agent trained with them is evaluated without them unless a scenario asks for them.
DISTURBANCE_OPTIONS = tuple(NOMINAL)
#: The measured quantities, in the state's order, and their units.
MEASURED = ("x", "y", "psi", "u", "v", "r")
MEASURED_UNITS = ("m", "m", "rad", "m/s", "m/s", "rad/s")


def without_disturbances(env_kwargs: Mapping) -> dict:
    """``env_kwargs`` less its :data:`DISTURBANCE_OPTIONS`: the formulation an agent was trained on, without
    the disturbances it was trained under."""
    return {key: value for key, value in env_kwargs.items() if key not in DISTURBANCE_OPTIONS}


def _non_negative(name: str, value: float) -> float:
    if not (is_finite_number(value) and value >= 0):
        raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    return float(value)


def _positive_or_none(name: str, value: float | None) -> float | None:
    if value is None:
        return None
    if not (is_finite_number(value) and value > 0):
        raise ValueError(f"{name} must be None (off) or a positive finite number, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class OceanCurrent:
    """An earth-frame current ``V_c = s [cos beta, sin beta]`` (speed ``s`` m/s, towards direction ``beta``).

    :param speed: the mean speed in m/s, or a range ``(low, high)`` it is drawn from (uniformly) per episode.
    :param direction: the mean direction the water flows towards (rad, from the x axis), or None: drawn
        uniformly in [-pi, pi) per episode.
    :param model: ``"constant"`` (the episode's speed and direction held) or ``"gauss-markov"``: each of speed
        and direction an Ornstein-Uhlenbeck process about its mean, ``dx = -(x - mean) dt / T + sigma
        sqrt(2 / T) dW`` (Fossen's first-order Gauss-Markov model), sampled exactly once per control period
        and started from its stationary law; the speed is kept >= 0.
    :param time_constant: ``T`` in seconds (gauss-markov).
    :param speed_std: the speed's stationary standard deviation ``sigma`` in m/s (gauss-markov).
    :param direction_std: the direction's stationary standard deviation in rad (gauss-markov).
    """

    speed: float | tuple[float, float] = 0.0
    direction: float | None = None
    model: str = "constant"
    time_constant: float = 60.0
    speed_std: float = 0.0
    direction_std: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.speed, (tuple, list)):
            if len(self.speed) != 2:
                raise ValueError(f"current speed must be a number or a range (low, high), got {self.speed!r}")
            low, high = (_non_negative("current speed", s) for s in self.speed)
            if low > high:
                raise ValueError(f"current speed range must have low <= high, got {self.speed!r}")
            object.__setattr__(self, "speed", (low, high))
        else:
            object.__setattr__(self, "speed", _non_negative("current speed", self.speed))
        if self.direction is not None:
            if not is_finite_number(self.direction):
                raise ValueError(f"current direction must be None (drawn) or a finite angle in rad, got {self.direction!r}")
            object.__setattr__(self, "direction", float(self.direction))
        if self.model not in CURRENT_MODELS:
            raise ValueError(f"current model must be one of {CURRENT_MODELS}, got {self.model!r}")
        if _positive_or_none("current time_constant", self.time_constant) is None:
            raise ValueError("current time_constant must be a positive number of seconds, got None")
        object.__setattr__(self, "time_constant", float(self.time_constant))
        object.__setattr__(self, "speed_std", _non_negative("current speed_std", self.speed_std))
        object.__setattr__(self, "direction_std", _non_negative("current direction_std", self.direction_std))

    @classmethod
    def from_option(cls, option: OceanCurrent | Mapping | float | None) -> OceanCurrent | None:
        """The env's ``current=`` argument: None (off), a speed in m/s, a mapping of this class's fields, or one."""
        if option is None or isinstance(option, OceanCurrent):
            return option
        if isinstance(option, Mapping):
            unknown = set(option) - {f.name for f in fields(cls)}
            if unknown:
                raise ValueError(f"current has unknown keys {sorted(unknown)}; use {[f.name for f in fields(cls)]}")
            return cls(**option)
        if is_number(option):
            return cls(speed=option)  # its speed check refuses a negative or non-finite one
        raise ValueError(f"current must be None, a speed in m/s, a mapping or an OceanCurrent, got {option!r}")

    def draw(self, rng: np.random.Generator) -> tuple[float, float, float, float]:
        """The episode's means and first sample: ``(mean speed, mean direction, speed, direction)``."""
        mean_speed = self.speed if not isinstance(self.speed, tuple) else float(rng.uniform(*self.speed))
        mean_direction = float(rng.uniform(-math.pi, math.pi)) if self.direction is None else self.direction
        if self.model == "constant":
            return mean_speed, mean_direction, mean_speed, mean_direction
        speed = max(0.0, mean_speed + self.speed_std * float(rng.standard_normal()))
        direction = mean_direction + self.direction_std * float(rng.standard_normal())
        return mean_speed, mean_direction, speed, direction

    def advance(self, means: tuple[float, float], speed: float, direction: float, dt: float,
                rng: np.random.Generator) -> tuple[float, float]:  # fmt: skip
        """Speed and direction ``dt`` seconds later (the exact Ornstein-Uhlenbeck transition)."""
        if self.model == "constant":
            return speed, direction
        a = math.exp(-dt / self.time_constant)
        b = math.sqrt(1.0 - a * a)
        speed = means[0] + a * (speed - means[0]) + b * self.speed_std * float(rng.standard_normal())
        direction = means[1] + a * (direction - means[1]) + b * self.direction_std * float(rng.standard_normal())
        return max(0.0, speed), direction

    @staticmethod
    def velocity(speed: float, direction: float) -> tuple[float, float]:
        """The earth-frame velocity ``[V_x, V_y]`` (m/s)."""
        return speed * math.cos(direction), speed * math.sin(direction)


def check_uncertainty(k: float) -> float:
    """``k`` of :func:`perturb_coefficients`: a number in [0, 1)."""
    if not (is_finite_number(k) and 0.0 <= k < 1.0):
        raise ValueError(f"coefficient_uncertainty must be in [0, 1), got {k!r}")
    return float(k)


def check_probability(p: float) -> float:
    """``disturbance_probability``: the share of episodes with their disturbances on, a number in [0, 1]."""
    if not (is_finite_number(p) and 0.0 <= p <= 1.0):
        raise ValueError(f"disturbance_probability must be in [0, 1], got {p!r}")
    return float(p)


def perturb_coefficients(coeffs: RemusCoefficients, k: float, rng: np.random.Generator) -> RemusCoefficients:
    """``coeffs`` with every hydrodynamic coefficient (:data:`HYDRODYNAMIC_COEFFICIENTS`: damping, added mass,
    rudder lift) multiplied by its own factor drawn uniformly in ``[1 - k, 1 + k]``; the rigid body's m, xg and
    Izz kept. ``k = 0`` returns coefficients equal to ``coeffs``. :class:`~envs.remus.RemusCoefficients` checks
    that the perturbed mass matrix stays positive definite (``ValueError`` otherwise)."""
    k = check_uncertainty(k)
    factors = rng.uniform(1.0 - k, 1.0 + k, size=len(HYDRODYNAMIC_COEFFICIENTS))
    return replace(
        coeffs, **{name: getattr(coeffs, name) * float(f) for name, f in zip(HYDRODYNAMIC_COEFFICIENTS, factors, strict=True)}
    )


@dataclass(frozen=True)
class SensorNoise:
    """Standard deviations of white Gaussian measurement noise, in physical units (:data:`MEASURED_UNITS`):
    ``x``, ``y`` (m), ``psi`` (rad), ``u``, ``v`` (m/s), ``r`` (rad/s). A new sample every control period."""

    x: float = 0.0
    y: float = 0.0
    psi: float = 0.0
    u: float = 0.0
    v: float = 0.0
    r: float = 0.0

    def __post_init__(self) -> None:
        for name in MEASURED:
            object.__setattr__(self, name, _non_negative(f"sensor_noise[{name!r}]", getattr(self, name)))

    @classmethod
    def from_option(cls, option: SensorNoise | Mapping | None) -> SensorNoise | None:
        """The env's ``sensor_noise=`` argument: None (off), a mapping of standard deviations, or one."""
        if option is None or isinstance(option, SensorNoise):
            return option
        if not isinstance(option, Mapping):
            raise ValueError(f"sensor_noise must be None or a mapping of standard deviations over {MEASURED}, got {option!r}")
        unknown = set(option) - set(MEASURED)
        if unknown:
            raise ValueError(f"sensor_noise has unknown keys {sorted(unknown)}; use {list(MEASURED)}")
        return cls(**option)

    def measure(self, state: tuple[float, ...], rng: np.random.Generator) -> tuple[float, ...]:
        """``state`` ``(x, y, psi, u, v, r)`` as measured: plus noise, the heading wrapped to [-pi, pi)."""
        std = (self.x, self.y, self.psi, self.u, self.v, self.r)
        noisy = [s + d * float(n) for s, d, n in zip(state, std, rng.standard_normal(6), strict=True)]
        noisy[2] = wrap_angle(noisy[2])
        return tuple(noisy)


class Actuators:
    """Between the (saturated, eq. 4) command and the input the vehicle feels, held over a control period:

    - rudder: ``delta_k = delta_{k-1} + clip(delta_cmd - delta_{k-1}, -rate Ts, rate Ts)`` (rate limit, rad/s);
    - thrust: ``xi_k = xi_{k-1} + (1 - exp(-Ts / T)) (xi_cmd - xi_{k-1})``: a first-order lag of time
      constant ``T`` s, sampled exactly at the control period.

    Both start an episode at 0 (a resting propeller and a centred rudder). Either may be None (off).
    """

    def __init__(self, max_rudder_rate: float | None, thrust_time_constant: float | None, Ts: float):
        self.max_rudder_rate = _positive_or_none("max_rudder_rate", max_rudder_rate)
        self.thrust_time_constant = _positive_or_none("thrust_time_constant", thrust_time_constant)
        self._rudder_step = None if self.max_rudder_rate is None else self.max_rudder_rate * Ts
        self._thrust_gain = None if self.thrust_time_constant is None else 1.0 - math.exp(-Ts / self.thrust_time_constant)
        self.reset()

    @property
    def active(self) -> bool:
        return self._rudder_step is not None or self._thrust_gain is not None

    def reset(self) -> None:
        self.thrust, self.rudder = 0.0, 0.0

    def apply(self, thrust: float, rudder: float) -> tuple[float, float]:
        """The input the vehicle feels for a command (thrust N, rudder rad), and the actuators' new state."""
        if self._thrust_gain is not None:
            thrust = self.thrust + self._thrust_gain * (thrust - self.thrust)
        if self._rudder_step is not None:
            rudder = self.rudder + min(max(rudder - self.rudder, -self._rudder_step), self._rudder_step)
        self.thrust, self.rudder = thrust, rudder
        return thrust, rudder
