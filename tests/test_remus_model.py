"""Hand-checked physics of the REMUS model (Appendix A)."""

import dataclasses
import math

import numpy as np
import pytest

from envs.remus import (
    MAX_RUDDER,
    MAX_THRUST,
    RemusCoefficients,
    coriolis_matrix,
    damping_matrix,
    input_matrix,
    integrate,
    mass_matrix,
    rotation_matrix,
    saturate,
    state_derivative,
)

P = RemusCoefficients()


def appendix_a_step(eta, phi, tau, Ts):
    """Eq. (8)-(9), written out here from the paper's Appendix A numbers, independently of envs.remus."""
    m, Izz = 30.48, 3.45
    Xuu, Xud = -1.62, -0.93
    Yvv, Yrr, Yuv, Yvd, Yrd, Yur, Yuud = -1310.0, 0.632, -28.6, -35.5, 1.93, 6.15, 9.64
    Nvv, Nrr, Nuv, Nvd, Nrd, Nur, Nuud = -3.18, -94.0, 10.62, 1.93, -4.88, -3.93, -6.15
    _x, _y, psi = eta
    u, v, r = phi
    M = np.array([[m - Xud, 0, 0], [0, m - Yvd, -Yrd], [0, -Nvd, Izz - Nrd]])
    c1 = -m * v + Yvd * v + Yrd * r
    c2 = m * u - Xud * u
    C = np.array([[0, 0, c1], [0, 0, c2], [-c1, -c2, 0]])
    D = np.array(
        [
            [-Xuu * abs(u), 0, 0],
            [0, -Yuv * u - Yvv * abs(v), -Yur * u - Yrr * abs(r)],
            [0, -Nuv * u - Nvv * abs(v), -Nur * u - Nrr * abs(r)],
        ]
    )
    G = np.array([[1, 0], [0, Yuud * u**2], [0, Nuud * u**2]])
    J = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0], [0, 0, 1]])
    F = G @ tau - C @ phi - D @ phi
    return eta + Ts * J @ phi, phi + Ts * np.linalg.solve(M, F)


def test_rest_stays_at_rest():
    state = (3.0, -2.0, 0.4, 0.0, 0.0, 0.0)
    for _ in range(100):
        state = integrate(state, (0.0, 0.0), 0.1)
    assert state == (3.0, -2.0, 0.4, 0.0, 0.0, 0.0)


def test_steady_thrust_9N_gives_2_357_m_per_s():
    state = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for _ in range(1500):  # 150 s
        state = integrate(state, (9.0, 0.0), 0.1)
    assert state[3] == pytest.approx(math.sqrt(9.0 / 1.62), abs=1e-3)
    assert state[3] == pytest.approx(2.357, abs=1e-3)
    assert state[4] == 0.0 and state[5] == 0.0 and state[1] == 0.0


def test_positive_rudder_gives_negative_yaw_rate():
    _, phi_dot = state_derivative(np.zeros(3), np.array([1.5, 0.0, 0.0]), np.array([20.0, 0.1]))
    assert phi_dot[2] < 0
    state = (0.0, 0.0, 0.0, 1.5, 0.0, 0.0)
    for _ in range(50):
        state = integrate(state, (20.0, 0.1), 0.1)
    assert state[5] < 0 and state[2] < 0


def test_euler_one_substep_is_eq_8_9():
    rng = np.random.default_rng(0)
    for _ in range(200):
        eta = rng.uniform([-20, -20, -math.pi], [20, 20, math.pi])
        phi = rng.uniform([-3, -1, -1.5], [7, 1, 1.5])
        tau = rng.uniform([-MAX_THRUST, -MAX_RUDDER], [MAX_THRUST, MAX_RUDDER])
        eta1, phi1 = appendix_a_step(eta, phi, tau, 0.1)
        got = integrate(np.concatenate([eta, phi]), tau, 0.1, method="euler", substeps=1)
        np.testing.assert_allclose(got, np.concatenate([eta1, phi1]), rtol=1e-12, atol=1e-12)


def test_matrix_form_equals_scalar_form():
    rng = np.random.default_rng(1)
    M = mass_matrix(P)
    for _ in range(100):
        eta = rng.uniform(-5, 5, 3)
        phi = rng.uniform([-3, -1, -1.5], [7, 1, 1.5])
        tau = rng.uniform(-1, 1, 2) * [MAX_THRUST, MAX_RUDDER]
        eta_dot, phi_dot = state_derivative(eta, phi, tau, P)
        C, D, G = coriolis_matrix(phi, P), damping_matrix(phi, P), input_matrix(phi, P)
        np.testing.assert_allclose(eta_dot, rotation_matrix(eta[2]) @ phi, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(M @ phi_dot, G @ tau - C @ phi - D @ phi, rtol=1e-10, atol=1e-10)
        assert abs(phi @ C @ phi) < 1e-9  # C is skew-symmetric: it does no work
    np.testing.assert_allclose(M, M.T)


def test_default_integrator_is_stable_and_accurate_under_full_thrust_and_rudder():
    """Against an independent reference: SciPy's DOP853 on eq. (1)-(2) at rtol 1e-11, every second of 100 s."""
    from scipy.integrate import solve_ivp

    for tau in [(MAX_THRUST, MAX_RUDDER), (MAX_THRUST, -MAX_RUDDER), (-MAX_THRUST, MAX_RUDDER), (20.0, 0.1)]:
        start = (0.0, 0.0, 0.5, 1.2, 0.1, 0.0)

        def rhs(_t, s, tau=tau):
            eta_dot, phi_dot = state_derivative(s[:3], s[3:], np.array(tau))
            return np.concatenate([eta_dot, phi_dot])

        reference = solve_ivp(rhs, (0.0, 100.0), start, method="DOP853", rtol=1e-11, atol=1e-12,
                              t_eval=np.arange(0.0, 100.5, 1.0))  # fmt: skip
        assert reference.success
        state, worst = start, 0.0
        for k in range(1, 1001):  # 100 s of the default rk4, 2 substeps
            state = integrate(state, tau, 0.1)
            if k % 10 == 0:
                worst = max(worst, float(np.max(np.abs(np.array(state) - reference.y[:, k // 10]))))
        assert all(map(math.isfinite, state))
        assert worst < 5e-5, (tau, worst)  # measured <= 8e-6 (docs/environment.md: about 1e-4 m over an episode)


def test_paper_single_euler_step_diverges_under_full_thrust_and_rudder():
    """The reason the default is not the paper's single Euler step (notes: NaN within ~5 s)."""
    state = (0.0, 0.0, 0.0, 1.2, 0.0, 0.0)
    with np.errstate(all="ignore"):
        for _ in range(200):
            state = integrate(state, (MAX_THRUST, MAX_RUDDER), 0.1, method="euler", substeps=1)
    assert not all(map(math.isfinite, state)) or abs(state[3]) > 100


def test_saturation_is_eq_4():
    low, high = np.array([-86.0, -MAX_RUDDER]), np.array([86.0, MAX_RUDDER])
    np.testing.assert_array_equal(saturate(np.array([100.0, -1.0]), low, high), [86.0, -MAX_RUDDER])
    np.testing.assert_array_equal(saturate(np.array([3.0, 0.1]), low, high), [3.0, 0.1])
    assert MAX_RUDDER == pytest.approx(0.23736, abs=1e-5)


def test_coefficients_are_frozen_and_replaceable():
    with pytest.raises(dataclasses.FrozenInstanceError):
        P.m = 10.0  # type: ignore[misc]
    heavier = dataclasses.replace(P, Xuu=-3.24)
    state = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for _ in range(1500):
        state = integrate(state, (9.0, 0.0), 0.1, heavier)
    assert state[3] == pytest.approx(math.sqrt(9.0 / 3.24), abs=1e-3)
    with pytest.raises(ValueError, match="Yvv"):
        RemusCoefficients(Yvv=float("nan"))


def test_integrate_rejects_bad_arguments():
    with pytest.raises(ValueError, match="method"):
        integrate((0,) * 6, (0, 0), 0.1, method="rk45")
    with pytest.raises(ValueError, match="substeps"):
        integrate((0,) * 6, (0, 0), 0.1, substeps=0)


@pytest.mark.parametrize("method, substeps", [("rk4", 2), ("rk4", 1), ("euler", 1), ("euler", 10)])
def test_the_compiled_model_is_the_interpreted_one_to_the_bit(method, substeps):
    # the simulator steps floats through numba's compilation of the model; the interpreter runs the same code
    # (the symbolic path's, here with math's cos and sin): the same operations in the same order, the same bits
    from envs.remus import _integrate_float, _symbolic_model

    assert hasattr(_integrate_float, "py_func")  # compiled (numba is a dependency), not the interpreted function
    interpreted = _symbolic_model(math.cos, math.sin)[1]
    k = RemusCoefficients().scalar_constants
    rng = np.random.default_rng(0)
    scale = np.array([30.0, 30.0, 4.0, 2.5, 1.0, 1.0])
    for _ in range(2000):
        state = [float(s) for s in rng.uniform(-1.0, 1.0, 6) * scale]
        tau = [float(rng.uniform(-MAX_THRUST, MAX_THRUST)), float(rng.uniform(-MAX_RUDDER, MAX_RUDDER))]
        euler = method == "euler"
        assert _integrate_float(*state, *tau, 0.1, k, euler, substeps) == interpreted(*state, *tau, 0.1, k, euler, substeps)
