"""The paper's 3-DOF horizontal-plane REMUS model (eq. 1-2, Appendix A), with no Gymnasium in it.

State: ``eta = [x, y, psi]`` (earth frame, m, m, rad) and ``phi = [u, v, r]`` (body frame: surge m/s,
sway m/s, yaw rate rad/s). Input: ``tau = [xi, delta]``, the propeller thrust in newtons and the
rudder angle in **radians**, both saturated by :func:`saturate` (the paper's ``sat``, eq. 4).

.. math::

    \\dot\\eta = J(\\psi)\\phi, \\qquad M\\dot\\phi + C(\\phi)\\phi + D(\\phi)\\phi = G(\\phi)\\tau

Sign convention (the paper's): a positive rudder angle gives a negative yaw rate (``Nuud < 0``).

The matrices are available one by one (:func:`mass_matrix`, :func:`coriolis_matrix`,
:func:`damping_matrix`, :func:`input_matrix`, :func:`rotation_matrix`) for analysis and
controllers; :func:`state_derivative` and :func:`integrate` evaluate the same equations in scalar
form, which is what a simulator needs to be fast. A test holds the two forms equal.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from functools import cached_property, lru_cache
from math import cos, sin
from types import FunctionType

import numpy as np

#: Saturation bound of the propeller thrust used in the paper (N).
MAX_THRUST = 86.0
#: Saturation bound of the rudder angle used in the paper: 13.6 degrees, in radians.
MAX_RUDDER = math.radians(13.6)

INTEGRATORS = ("euler", "rk4")


@dataclass(frozen=True)
class RemusCoefficients:
    """REMUS rigid-body and hydrodynamic coefficients, Appendix A of the paper.

    Names follow Fossen / Prestero: ``Xuu`` is :math:`X_{u|u|}`, ``Yvv`` is :math:`Y_{v|v|}`,
    ``Xud`` is :math:`X_{\\dot u}`, ``Yuud`` is :math:`Y_{uu\\delta}` and so on. The instance is
    frozen: use :func:`dataclasses.replace` to study model uncertainty, e.g.
    ``replace(RemusCoefficients(), Xuu=-1.2 * 1.62)``.
    """

    m: float = 30.48  # kg, mass
    xg: float = 0.0  # m, x-position of the centre of gravity
    Izz: float = 3.45  # kg m^2, yaw moment of inertia
    Xu: float = 0.0  # kg/s
    Xuu: float = -1.62  # kg/m
    Xud: float = -0.930  # kg, added mass
    Yv: float = 0.0  # kg/s
    Yr: float = 0.0  # kg m/s
    Yvv: float = -1.31e3  # kg/m
    Yrr: float = 0.632  # kg m/rad^2 (cross-coupling term: the positive sign is right)
    Yuv: float = -28.6  # kg/m
    Yvd: float = -35.5  # kg, added mass
    Yrd: float = 1.93  # kg m/rad, added mass
    Yur: float = 6.15  # kg/rad
    Yuud: float = 9.64  # kg/(m rad), rudder lift
    Nv: float = 0.0  # kg m/s
    Nr: float = 0.0  # kg m^2/s
    Nvv: float = -3.18  # kg
    Nrr: float = -94.0  # kg m^2/rad^2
    Nuv: float = 10.62  # kg
    Nvd: float = 1.93  # kg m, added mass
    Nrd: float = -4.88  # kg m^2/rad, added mass
    Nur: float = -3.93  # kg m/rad
    Nuud: float = -6.15  # kg/rad, rudder moment

    def __post_init__(self) -> None:
        for f in fields(self):
            name, value = f.name, getattr(self, f.name)
            if not math.isfinite(value):
                raise ValueError(f"RemusCoefficients.{name} must be finite, got {value!r}")
        M = self.mass_matrix
        if np.linalg.eigvalsh(0.5 * (M + M.T)).min() <= 0:
            raise ValueError(f"RemusCoefficients: the mass matrix M must be positive definite (x' M x > 0), got {M.tolist()}")

    @cached_property
    def mass_matrix(self) -> np.ndarray:
        """M, Appendix A: rigid-body inertia plus added mass (constant)."""
        m1 = self.m - self.Xud
        m2 = self.m - self.Yvd
        m3 = self.m * self.xg - self.Yrd
        m4 = self.m * self.xg - self.Nvd
        m5 = self.Izz - self.Nrd
        return np.array([[m1, 0.0, 0.0], [0.0, m2, m3], [0.0, m4, m5]])

    @cached_property
    def scalar_constants(self) -> tuple[float, ...]:
        """Constants of the scalar right-hand side, in the order :func:`_rhs` unpacks them."""
        minv = np.linalg.inv(self.mass_matrix)
        kv = -self.m + self.Yvd  # c1 = kv v + kr r
        kr = -self.m * self.xg + self.Yrd
        ku = self.m - self.Xud  # c2 = ku u
        return tuple(
            float(c)
            for c in (
                minv[0, 0], minv[1, 1], minv[1, 2], minv[2, 1], minv[2, 2],
                kv, kr, ku,
                self.Xu, self.Xuu,
                self.Yv, self.Yuv, self.Yvv, self.Yr, self.Yur, self.Yrr, self.Yuud,
                self.Nv, self.Nuv, self.Nvv, self.Nr, self.Nur, self.Nrr, self.Nuud,
            )
        )  # fmt: skip


def wrap_angle(angle: float | np.ndarray) -> float | np.ndarray:
    """``angle`` wrapped to [-pi, pi) (a number, or each element of an array)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def saturate(tau: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The paper's sat() (eq. 4), element-wise: ``low <= sat(tau) <= high``."""
    return np.minimum(np.maximum(tau, low), high)


def rotation_matrix(psi: float) -> np.ndarray:
    """J(psi) of eq. (1): body-frame velocities to earth-frame rates."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def mass_matrix(coeffs: RemusCoefficients) -> np.ndarray:
    """M of eq. (2), Appendix A."""
    return coeffs.mass_matrix.copy()


def coriolis_matrix(phi: np.ndarray, coeffs: RemusCoefficients) -> np.ndarray:
    """C(phi) of eq. (2), Appendix A (skew-symmetric)."""
    u, v, r = phi
    p = coeffs
    c1 = -p.m * v - p.m * p.xg * r + p.Yvd * v + p.Yrd * r
    c2 = p.m * u - p.Xud * u
    return np.array([[0.0, 0.0, c1], [0.0, 0.0, c2], [-c1, -c2, 0.0]])


def damping_matrix(phi: np.ndarray, coeffs: RemusCoefficients) -> np.ndarray:
    """D(phi) of eq. (2), Appendix A (dissipative only for u > 0)."""
    u, v, r = phi
    p = coeffs
    d1 = -p.Xu - p.Xuu * abs(u)
    d2 = -p.Yv - p.Yuv * u - p.Yvv * abs(v)
    d3 = -p.Yr - p.Yur * u - p.Yrr * abs(r)
    d4 = -p.Nv - p.Nuv * u - p.Nvv * abs(v)
    d5 = -p.Nr - p.Nur * u - p.Nrr * abs(r)
    return np.array([[d1, 0.0, 0.0], [0.0, d2, d3], [0.0, d4, d5]])


def input_matrix(phi: np.ndarray, coeffs: RemusCoefficients) -> np.ndarray:
    """G(phi) of eq. (2), Appendix A: thrust acts on surge, the rudder's lift scales with u^2."""
    u = phi[0]
    return np.array([[1.0, 0.0], [0.0, coeffs.Yuud * u * u], [0.0, coeffs.Nuud * u * u]])


def _rhs(psi, u, v, r, thrust, rudder, k):
    """Scalar right-hand side of eq. (1)-(2): returns (xdot, ydot, psidot, udot, vdot, rdot).

    Plain arithmetic, ``abs``, ``cos`` and ``sin`` only: for a 6-state model many times faster than small numpy
    matrix products, and it is the hot path of the simulator. Symbolic types go through the same code with their
    own ``cos`` and ``sin`` (:func:`_symbolic_model`): that is how the NMPC controller gets the exact same model.
    """
    (i11, i22, i23, i32, i33, kv, kr, ku, Xu, Xuu,
     Yv, Yuv, Yvv, Yr, Yur, Yrr, Yuud, Nv, Nuv, Nvv, Nr, Nur, Nrr, Nuud) = k  # fmt: skip
    c1 = kv * v + kr * r
    c2 = ku * u
    uu = u * u
    av = abs(v)
    ar = abs(r)
    # F = G tau - C phi - D phi (eq. 9), row by row
    f1 = thrust - c1 * r + (Xu + Xuu * abs(u)) * u
    f2 = Yuud * uu * rudder - c2 * r + (Yv + Yuv * u + Yvv * av) * v + (Yr + Yur * u + Yrr * ar) * r
    f3 = Nuud * uu * rudder + c1 * u + c2 * v + (Nv + Nuv * u + Nvv * av) * v + (Nr + Nur * u + Nrr * ar) * r
    cs = cos(psi)
    sn = sin(psi)
    return (cs * u - sn * v, sn * u + cs * v, r, i11 * f1, i22 * f2 + i23 * f3, i32 * f2 + i33 * f3)


def _integrate(x, y, psi, u, v, r, thrust, rudder, dt, k, euler, substeps):
    """The state after ``dt``: ``substeps`` Euler steps (``euler``) or classical Runge-Kutta steps of :func:`_rhs`."""
    h = dt / substeps
    if euler:
        for _ in range(substeps):
            dx, dy, dpsi, du, dv, dr = _rhs(psi, u, v, r, thrust, rudder, k)
            x, y, psi, u, v, r = x + h * dx, y + h * dy, psi + h * dpsi, u + h * du, v + h * dv, r + h * dr
        return x, y, psi, u, v, r
    h2 = 0.5 * h
    h6 = h / 6.0
    for _ in range(substeps):
        a = _rhs(psi, u, v, r, thrust, rudder, k)
        b = _rhs(psi + h2 * a[2], u + h2 * a[3], v + h2 * a[4], r + h2 * a[5], thrust, rudder, k)
        c = _rhs(psi + h2 * b[2], u + h2 * b[3], v + h2 * b[4], r + h2 * b[5], thrust, rudder, k)
        d = _rhs(psi + h * c[2], u + h * c[3], v + h * c[4], r + h * c[5], thrust, rudder, k)
        x += h6 * (a[0] + 2.0 * (b[0] + c[0]) + d[0])
        y += h6 * (a[1] + 2.0 * (b[1] + c[1]) + d[1])
        psi += h6 * (a[2] + 2.0 * (b[2] + c[2]) + d[2])
        u += h6 * (a[3] + 2.0 * (b[3] + c[3]) + d[3])
        v += h6 * (a[4] + 2.0 * (b[4] + c[4]) + d[4])
        r += h6 * (a[5] + 2.0 * (b[5] + c[5]) + d[5])
    return x, y, psi, u, v, r


def _compiled() -> Callable:
    """:func:`_integrate` on floats compiled by numba (cached on disk; no fast-math, so the same operations in the
    same order as the interpreter's and the same bits: tests/test_remus_model.py): a call costs 2-3 us instead of
    ~8 us, nearly all of it numba's dispatch. The interpreted function where numba is not installed."""
    try:
        from numba import njit
        from numba.extending import register_jitable
    except ImportError:  # pragma: no cover - numba is a dependency
        return _integrate
    register_jitable(_rhs)  # _rhs stays itself, and compiled code may call it
    return njit(cache=True)(_integrate)


_integrate_float = _compiled()


@lru_cache(maxsize=8)
def _symbolic_model(cos: Callable, sin: Callable) -> tuple[Callable, Callable]:
    """:func:`_rhs` and :func:`_integrate`, the same code with ``cos`` and ``sin`` of a symbolic type (CasADi's)."""
    names = {**globals(), "cos": cos, "sin": sin}
    rhs = FunctionType(_rhs.__code__, names, "_rhs")
    names["_rhs"] = rhs
    return rhs, FunctionType(_integrate.__code__, names, "_integrate")


def state_derivative(
    eta: np.ndarray, phi: np.ndarray, tau: np.ndarray, coeffs: RemusCoefficients = RemusCoefficients()
) -> tuple[np.ndarray, np.ndarray]:
    """Continuous-time dynamics, eq. (1)-(2): returns ``(eta_dot, phi_dot)``.

    ``tau`` is used as given (already saturated): call :func:`saturate` first to apply eq. (4).
    """
    d = _rhs(float(eta[2]), float(phi[0]), float(phi[1]), float(phi[2]), float(tau[0]), float(tau[1]),
             coeffs.scalar_constants)  # fmt: skip
    return np.array(d[:3]), np.array(d[3:])


def integrate(
    state: tuple[float, ...] | np.ndarray,
    tau: tuple[float, float] | np.ndarray,
    dt: float,
    coeffs: RemusCoefficients = RemusCoefficients(),
    method: str = "rk4",
    substeps: int = 2,
) -> tuple[float, ...]:
    """Advance ``state = (x, y, psi, u, v, r)`` over one control period ``dt`` with ``tau`` held.

    - ``method="euler", substeps=1`` is the paper's discretisation, eq. (8)-(9), exactly.
      It is unstable at dt = 0.1 s under high thrust with full rudder (the fastest eigenvalue is
      about -30 1/s there, so ``|1 + dt * lambda| > 1``).
    - ``method="rk4", substeps=2`` (our default, see ``docs/environment.md``) is the classical
      Runge-Kutta scheme on dt/2 sub-intervals: stable for every admissible state and input and
      accurate to about 1e-4 m over a 100 s episode, at 8 evaluations of the right-hand side
      per period (ten Euler substeps, also stable, cost 10 and are first-order accurate).

    Returns the new state as a tuple of floats; psi is not wrapped here.
    """
    if method not in INTEGRATORS:
        raise ValueError(f"method must be one of {INTEGRATORS}, got {method!r}")
    if not (isinstance(substeps, (int, np.integer)) and substeps >= 1):
        raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")
    x, y, psi, u, v, r = (float(s) for s in state)
    return integrate_unchecked(x, y, psi, u, v, r, float(tau[0]), float(tau[1]), dt, coeffs.scalar_constants, method, substeps)


def integrate_unchecked(x, y, psi, u, v, r, thrust, rudder, dt, k, method, substeps, cos=math.cos, sin=math.sin):
    """:func:`integrate` without argument checks (the simulator's hot path; symbolic types too, with their
    ``cos`` and ``sin``)."""
    if cos is math.cos and sin is math.sin:
        return _integrate_float(x, y, psi, u, v, r, thrust, rudder, dt, k, method == "euler", substeps)
    return _symbolic_model(cos, sin)[1](x, y, psi, u, v, r, thrust, rudder, dt, k, method == "euler", substeps)
