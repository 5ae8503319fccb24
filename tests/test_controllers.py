"""Baseline controllers and the one evaluation path."""

import logging

import gymnasium as gym
import numpy as np
import pytest

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg.controllers import CONTROLLERS, LOSPID, NMPC, PIDNN, make_controller, steady_turn_radius
from sb3_mpqdpg.evaluate import evaluate, main, parse_start, split_label
from sb3_mpqdpg.evaluation import line_styles, run_episode

from envs.trajectories import PAPER_FIXED_START as PAPER_START

#: RMS tracking error after the first 20 s from the paper's fixed start on RT1, measured
#: (los-pid 0.072 m, pidnn 0.114 m, rbf-nn 0.063 m; docs/controllers.md), with ~40% to spare.
LATE_RMS_BOUND = {"los-pid": 0.10, "pidnn": 0.16, "rbf-nn": 0.09}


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


def test_nmpc_is_no_worse_than_los_pid(rt1):
    los = run_episode(LOSPID(rt1), rt1, seed=0, options=PAPER_START)
    nmpc_controller = NMPC(rt1)
    nmpc = run_episode(nmpc_controller, rt1, seed=0, options=PAPER_START)
    assert nmpc.total_reward >= los.total_reward
    assert nmpc_controller.failures == 0


def test_pidnn_weights_come_from_pso_and_learn_online(rt1):
    controller = PIDNN(rt1)
    assert controller.weights.shape == (6,) and np.all(controller.weights >= 0)
    np.testing.assert_array_equal(PIDNN(rt1).weights, controller.weights)  # seeded and cached
    run_episode(controller, rt1, seed=0, options=PAPER_START)
    assert not np.array_equal(controller.heading.w_out, controller.weights[:3])  # online back-propagation
    controller.reset()
    np.testing.assert_array_equal(controller.heading.w_out, controller.weights[:3])
    with pytest.raises(ValueError, match="weights"):
        PIDNN(rt1, weights=np.ones(4))


def test_pso_leaves_logging_and_the_working_directory_alone(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    root_handlers = list(logging.getLogger().handlers)
    PIDNN(gym.make("RemusTracking-RT1-v0", episode_steps=20))  # a task of its own: the PSO runs
    assert list(tmp_path.iterdir()) == []  # pyswarms' default set-up writes report.log here
    assert logging.getLogger().handlers == root_handlers


def test_steady_turn_radius_is_6_05_m():
    assert steady_turn_radius() == pytest.approx(6.05, abs=0.01)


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


def test_bad_names_and_arguments(tmp_path, rt1):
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
    with pytest.raises(SystemExit):
        main(["no-such-controller", "--episodes", "1", "--out", str(tmp_path)])
    assert sorted(CONTROLLERS) == ["los-pid", "nmpc", "pidnn", "rbf-nn"]
