"""Baseline controllers and the one evaluation path."""

import csv
import logging
import math

import gymnasium as gym
import numpy as np
import pytest

import sb3_mpqdpg  # noqa: F401
from envs import MAX_RUDDER, state_derivative
from envs.trajectories import FIXED_STARTS
from envs.controllers import CONTROLLERS, LOSPID, NMPC, PIDNN, RBFNN, make_controller, steady_turn_radius
from envs.controllers.pidnn import PSO_BOUNDS, PIDNNChannel
from envs.controllers.rbfnn import RBFNetwork
from sb3_mpqdpg.evaluate import evaluate, main, parse_start, split_label
from sb3_mpqdpg.rollout import line_styles, run_episode

from envs.trajectories import PAPER_FIXED_START as PAPER_START

#: RMS tracking error after the first 20 s from the paper's fixed start on RT1, measured
#: (los-pid 0.072 m, pidnn 0.114 m, rbf-nn 0.063 m; docs/controllers.md), with ~40% to spare.
LATE_RMS_BOUND = {"los-pid": 0.10, "pidnn": 0.16, "rbf-nn": 0.09}
#: RT2 from its fixed start (envs.trajectories.FIXED_STARTS): (total reward, late RMS error) bounds over the measured
#: los-pid -245.3 / 0.389 m and rbf-nn -403.2 / 0.436 m (the crests' 4 m radius is tighter than the vehicle's turn)
RT2_BOUNDS = {"los-pid": (-270.0, 0.43), "rbf-nn": (-445.0, 0.48)}


def late_rms(record, after=20.0):
    late = record.error_norm[record.t[:-1] >= after]
    return float(np.sqrt(np.mean(late**2)))


@pytest.fixture(scope="module")
def rt1():
    return gym.make("RemusTracking-RT1-v0")


@pytest.mark.parametrize("name", ["los-pid", "pidnn", "rbf-nn"])
def test_controllers_track_rt1_from_the_paper_start(name, rt1):
    record = run_episode(make_controller(name, rt1), rt1, seed=0, options=PAPER_START)
    assert not record.diverged and len(record.rewards) == 1000
    assert late_rms(record) < LATE_RMS_BOUND[name]


@pytest.mark.parametrize("name", ["los-pid", "rbf-nn"])
def test_controllers_track_rt2_from_its_fixed_start(name):
    rt2 = gym.make("RemusTracking-RT2-v0")
    record = run_episode(make_controller(name, rt2), rt2, seed=0, options=FIXED_STARTS["RT2"])
    total, rms = RT2_BOUNDS[name]
    assert not record.diverged and record.total_reward > total and late_rms(record) < rms


def test_nmpc_is_no_worse_than_los_pid_and_tracks_within_its_measured_cost(rt1):
    los = run_episode(LOSPID(rt1), rt1, seed=0, options=PAPER_START)
    nmpc_controller = NMPC(rt1)
    nmpc = run_episode(nmpc_controller, rt1, seed=0, options=PAPER_START)
    assert nmpc.total_reward >= los.total_reward
    assert nmpc_controller.failures == 0
    # measured -438.1 and 0.053 m (docs/results.md); LOS-PID -584.9, 0.072 m
    assert nmpc.total_reward > -460.0 and late_rms(nmpc) < 0.065


def test_pidnn_weights_come_from_pso_and_learn_online(rt1):
    controller = PIDNN(rt1)
    assert controller.weights.shape == (6,) and np.all(controller.weights >= PSO_BOUNDS[0])
    assert np.all(controller.weights <= PSO_BOUNDS[1])
    run_episode(controller, rt1, seed=0, options=PAPER_START)
    assert not np.array_equal(controller.heading.w_out, controller.weights[:3])  # online back-propagation
    controller.reset()
    np.testing.assert_array_equal(controller.heading.w_out, controller.weights[:3])
    with pytest.raises(ValueError, match="weights"):
        PIDNN(rt1, weights=np.ones(4))


def test_one_pidnn_update_by_hand():
    """Two steps of a channel: P, I, D neurons, then one back-propagation step of J = e^2 / 2 (Appendix B's rates)."""
    w_out0, Ts, e1, e2 = np.array([2.0, 0.5, 0.1]), 0.1, 0.3, 0.2
    channel = PIDNNChannel(w_out0, Ts)
    assert channel.step(e1) == pytest.approx(2.0 * e1 + 0.5 * e1 * Ts + 0.1 * 0.0)  # no derivative at the first step
    o1 = np.array([e1, e1 * Ts, 0.0])
    w_in = 1.0 + 0.005 * e2 * w_out0 * e1  # every neuron unsaturated: d o / d net = 1
    w_out = w_out0 + 0.001 * e2 * o1
    net = w_in * e2
    expected = w_out @ [net[0], e1 * Ts + net[1] * Ts, (net[2] - e1) / Ts]
    assert channel.step(e2) == pytest.approx(expected, rel=1e-12)
    np.testing.assert_allclose(channel.w_in, w_in, rtol=1e-12)
    np.testing.assert_allclose(channel.w_out, w_out, rtol=1e-12)
    # a saturated neuron passes no gradient to its input weight
    saturated = PIDNNChannel(w_out0, Ts, limit=0.25)
    saturated.step(e1)  # P: 0.3 > 0.25
    saturated.step(e2)
    assert saturated.w_in[0] == 1.0 and saturated.w_in[1] != 1.0


def test_rbf_basis_and_adaptation_by_hand():
    net = RBFNetwork([[0.0, 1.0], [-1.0, 1.0]], scale=np.array([0.5, 2.0]))
    z = np.array([0.25, 0.5])
    expected = [math.exp(-0.5 * (((z[0] - c0) / 0.5) ** 2 + ((z[1] - c1) / 2.0) ** 2)) for c0 in (0, 1) for c1 in (-1, 1)]
    np.testing.assert_allclose(net.basis(z), expected, rtol=1e-12)
    net.weights[:] = [1.0, -2.0, 0.5, 0.0]
    h, s, step, sigma = net.basis(z), 0.3, 0.05, 0.1
    net.adapt(h, s, step, sigma)  # W <- exp(-step sigma) W + step h s: W_dot = Gamma (h s - sigma W)
    np.testing.assert_allclose(net.weights, math.exp(-step * sigma) * np.array([1.0, -2.0, 0.5, 0.0]) + step * h * s)


def test_rbfnn_first_step_adapts_from_zero_by_its_law(rt1):
    controller = RBFNN(rt1)
    obs, _ = rt1.reset(seed=0, options=PAPER_START)
    state = rt1.unwrapped.state
    _x, _y, psi, u, _v, r = state
    psi_d, _speed, r_ff = controller.guidance(0.0, state, controller.k_pos, controller.v_corr_max)
    e_psi = (psi_d - psi + math.pi) % (2 * math.pi) - math.pi
    s = r_ff + controller.lam * e_psi - r
    h = controller.heading_net.basis(np.array([e_psi, r, u]))
    controller.predict(obs)
    np.testing.assert_allclose(controller.heading_net.weights, rt1.unwrapped.Ts * controller.gamma * h * s, rtol=1e-12)


def test_pso_runs_seeded_and_leaves_logging_and_the_working_directory_alone(tmp_path, monkeypatch):
    from envs.controllers import pidnn

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(pidnn, "_PSO_CACHE", {})  # so the PSO runs, whatever other tests cached
    monkeypatch.setattr(pidnn, "PSO_SEEDS", (0,))  # one start per particle: a quarter of the work
    root_handlers = list(logging.getLogger().handlers)
    env = gym.make("RemusTracking-RT1-v0", episode_steps=20)
    first = PIDNN(env).weights
    assert len(pidnn._PSO_CACHE) == 1  # it ran
    assert list(tmp_path.iterdir()) == []  # pyswarms' default set-up writes report.log here
    assert logging.getLogger().handlers == root_handlers
    pidnn._PSO_CACHE.clear()
    np.testing.assert_array_equal(PIDNN(env).weights, first)  # seeded: the same swarm again, not the cache


def test_steady_turn_radius_is_6_05_m_the_fixed_point_of_phi_dot():
    """R = U / |r| at the (u, v, r) where phi_dot = 0 under full rudder (Newton on eq. (2)), against the simulation."""
    thrust, rudder = 9.0, MAX_RUDDER
    phi = np.array([1.5, 0.0, -0.3])
    for _ in range(50):
        f = state_derivative(np.zeros(3), phi, np.array([thrust, rudder]))[1]
        jac = np.column_stack([(state_derivative(np.zeros(3), phi + dp, np.array([thrust, rudder]))[1] - f) / 1e-7
                               for dp in np.eye(3) * 1e-7])  # fmt: skip
        phi = phi - np.linalg.solve(jac, f)
    assert np.abs(state_derivative(np.zeros(3), phi, np.array([thrust, rudder]))[1]).max() < 1e-10
    radius = math.hypot(phi[0], phi[1]) / abs(phi[2])
    assert radius == pytest.approx(6.05, abs=0.005)
    assert steady_turn_radius() == pytest.approx(radius, rel=1e-4)
    # all forces scale with u^2: the same radius at another thrust
    phi_86 = phi * math.sqrt(86.0 / thrust)
    assert np.abs(state_derivative(np.zeros(3), phi_86, np.array([86.0, rudder]))[1]).max() < 1e-8


def test_predict_follows_sb3_shapes_and_resets_per_episode(rt1):
    controller = make_controller("rbf-nn", rt1)
    obs, _ = rt1.reset(seed=0)
    action, state = controller.predict(obs)
    assert action.shape == (2,) and action.dtype == np.float32 and state is None
    assert controller.predict(obs[None])[0].shape == (1, 2)
    assert np.all(action >= rt1.action_space.low) and np.all(action <= rt1.action_space.high)
    for _ in range(50):
        rt1.step(controller.predict(obs)[0])
    assert np.any(controller.heading_net.weights != 0)
    obs, _ = rt1.reset(seed=1)
    action = controller.predict(obs)[0]  # time back to 0: a new episode, adaptive weights from zero
    fresh = make_controller("rbf-nn", rt1)
    np.testing.assert_array_equal(action, fresh.predict(obs)[0])
    np.testing.assert_array_equal(controller.heading_net.weights, fresh.heading_net.weights)


def test_common_evaluation_path(tmp_path, capsys):
    results = evaluate(["los-pid", "rbf-nn"], "RemusTracking-RT2-v0", episodes=2, seed=3, out=tmp_path)
    assert set(results) == {"los-pid", "rbf-nn"}
    lines = (tmp_path / "summary.csv").read_text().splitlines()
    assert len(lines) == 1 + 4 and lines[0].startswith("controller,episode,seed,total_reward,rms_error")
    # the printed table is saved as it was printed, one row per controller with its mean total reward
    table = (tmp_path / "table.txt").read_text()
    assert table in capsys.readouterr().out and len(table.splitlines()) == 2 + 2
    for name, records in results.items():
        row = next(line for line in table.splitlines() if line.startswith(name))
        assert float(row.split()[1]) == pytest.approx(np.mean([r.total_reward for r in records]), abs=0.05)
    assert (tmp_path / "RemusTracking-RT2-v0.png").stat().st_size > 10_000
    # where along the episode: ten 10-s windows per controller, whose tracking costs add up to the episodes' mean
    phases = list(csv.DictReader((tmp_path / "phases.csv").open()))
    assert [row["controller"] for row in phases] == ["los-pid"] * 10 + ["rbf-nn"] * 10
    for name, records in results.items():
        total = sum(float(row["tracking_cost"]) for row in phases if row["controller"] == name)
        assert total == pytest.approx(np.mean([r.tracking_cost for r in records]), rel=1e-9)
    assert (tmp_path / "phases.png").stat().st_size > 10_000
    # the same starts for every controller
    np.testing.assert_array_equal(results["los-pid"][1].state[0], results["rbf-nn"][1].state[0])


def test_figure_lines_stay_distinct_past_the_colour_cycle():
    # the fixed-start figures hold a dozen controllers: no two may share colour and line style
    styles = line_styles(40)
    assert len(set(styles)) == 40 and styles[0] != styles[10] and styles[0][0] == styles[10][0]
    with pytest.raises(ValueError, match="n=41"):
        line_styles(41)


def test_a_saved_model_goes_through_the_same_path(tmp_path):
    from sb3_mpqdpg import MPQDPG

    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", policy_kwargs={"net_arch": [8, 8]}, device="cpu")
    model.save(tmp_path / "tiny")
    results = evaluate([str(tmp_path / "tiny.zip"), "los-pid"], "RemusTracking-RT1-v0", episodes=1, seed=0,
                       start=PAPER_START, ts=0.05, out=tmp_path / "out")  # fmt: skip
    assert len(results["tiny"][0].rewards) == 2000  # 100 s at Ts = 0.05
    # labels may hold "=" and ","; two controllers of one name are refused rather than overwritten
    tiny = tmp_path / "tiny.zip"
    results = evaluate([f"n=2, x0.01={tiny}", f"n=4=mpqdpg:{tiny}"], "RemusTracking-RT1-v0", episodes=1, seed=0, out=None)
    assert list(results) == ["n=2, x0.01", "n=4"]
    assert split_label("los-pid") == (None, "los-pid") and split_label("a=b=missing.zip") == ("a", "b=missing.zip")
    with pytest.raises(ValueError, match="two controllers"):
        evaluate([str(tiny), f"tiny={tiny}"], "RemusTracking-RT1-v0", episodes=1, seed=0, out=None)


def test_bad_names_and_arguments(tmp_path, rt1, capsys):
    with pytest.raises(ValueError, match="unknown controller"):
        make_controller("lqr", rt1)
    with pytest.raises(ValueError, match="RemusTracking"):
        LOSPID(gym.make("Pendulum-v1"))
    with pytest.raises(ValueError, match="k_pos"):
        LOSPID(rt1, k_pos=-1.0)
    with pytest.raises(ValueError, match="horizon"):
        NMPC(rt1, horizon=0)
    with pytest.raises(ValueError, match="episodes"):
        evaluate(["los-pid"], "RemusTracking-RT1-v0", episodes=0, seed=0, out=None)
    with pytest.raises(ValueError, match="start"):
        parse_start("1,2,3")
    with pytest.raises(ValueError, match="k_r"):
        LOSPID(rt1, k_r=-0.5)
    with pytest.raises(ValueError, match="u_min must be < u_max"):
        LOSPID(rt1, u_min=2.0, u_max=1.0)
    for gain in ("lam", "k_s", "gamma", "k_u", "gamma_u", "sigma"):
        with pytest.raises(ValueError, match=gain):
            RBFNN(rt1, **{gain: -1.0})
    with pytest.raises(ValueError, match="terminal_weight"):
        NMPC(rt1, terminal_weight=-1.0)
    with pytest.raises(SystemExit) as exited:
        main(["no-such-controller", "--episodes", "1", "--out", str(tmp_path)])
    assert exited.value.code == 2 and "unknown controller 'no-such-controller'" in capsys.readouterr().err
    assert sorted(CONTROLLERS) == ["los-pid", "nmpc", "pidnn", "rbf-nn"]
