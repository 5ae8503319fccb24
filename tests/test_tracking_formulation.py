"""The tracking formulation (ours): body-frame observation, log-cost reward, paper-unit bookkeeping."""

import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env

from envs import RemusTrackingEnv, rt1, rt2
from envs.remus_tracking import step_periods
from envs.trajectories import PAPER_TASKS
from sb3_mpqdpg.rollout import run_episode

TRACKING = {"observation": "tracking", "reward": "log"}


def _actions(n, seed=0):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-20.0, 60.0, n), rng.uniform(-0.24, 0.24, n)])


def _side_by_side(a, b, reset_seed, actions):
    """Reset both envs with ``reset_seed`` and send each the same actions: ``(reward_a, info_a, reward_b, info_b)``."""
    a.reset(seed=reset_seed)
    b.reset(seed=reset_seed)
    for action in actions:
        _, reward_a, *_, info_a = a.step(action)
        _, reward_b, *_, info_b = b.step(action)
        yield reward_a, info_a, reward_b, info_b


def test_checkers_pass_and_the_box_holds_19_values():
    env = RemusTrackingEnv("RT2", **TRACKING)
    gym_check_env(env, skip_render_check=True)
    assert env.observation_space.shape == (19,)
    assert RemusTrackingEnv("RT1", observation="tracking", lookahead=(1, 10)).observation_space.shape == (13,)


@pytest.mark.parametrize(("name", "channels"), [("RT1", {}), ("RT2", {}), ("RT1", {"fine_scale": 0.5, "integral_time": 10.0})])
def test_observation_is_unchanged_when_the_whole_scene_is_translated_and_rotated(name, channels):
    theta, shift = 2.1, np.array([130.0, -75.0])
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    reference = PAPER_TASKS[name].reference

    def moved(t):
        return rot @ np.asarray(reference(t)) + shift

    start = {"eta": [15.3, 0.4, 1.2] if name == "RT1" else [-40.5, 0.6, 1.4], "phi": [1.2, 0.1, -0.05]}
    eta = np.asarray(start["eta"])
    start_moved = {"eta": [*(rot @ eta[:2] + shift), eta[2] + theta], "phi": start["phi"]}
    env = RemusTrackingEnv(reference, observation="tracking", **channels)
    env_moved = RemusTrackingEnv(moved, observation="tracking", **channels)
    obs, _ = env.reset(options=start)
    obs_moved, _ = env_moved.reset(options=start_moved)
    differ = 0
    for action in _actions(200):
        np.testing.assert_allclose(obs_moved, obs, atol=2e-5)
        differ += int(np.any(np.abs(obs) < 0.999))
        obs, reward, *_ = env.step(action)
        obs_moved, reward_moved, *_ = env_moved.step(action)
        assert reward_moved == pytest.approx(reward, rel=1e-6, abs=1e-9)
    assert differ == 200  # not a clipped observation passing for an invariant one
    # the paper's observation (absolute positions) is not invariant
    paper, paper_moved = RemusTrackingEnv(reference), RemusTrackingEnv(moved)
    assert not np.allclose(paper.reset(options=start)[0], paper_moved.reset(options=start_moved)[0], atol=1e-3)


@pytest.mark.parametrize(
    ("name", "options"),
    [
        ("RT1", {}),
        ("RT2", {"fine_scale": 0.5, "integral_time": 10.0}),
        ("RT2", {"residual": "los-pid", "residual_scale": 0.5}),
    ],
)
def test_the_mirrored_scene_gives_the_mirrored_observation_and_the_same_reward(name, options):
    reference = PAPER_TASKS[name].reference

    def mirrored(t):  # the whole scene mirrored across the earth frame's x axis
        x, y = reference(t)
        return np.array([x, -y])

    kwargs = {**TRACKING, "precision_scale": 0.5, **options}
    env, env_mirrored = RemusTrackingEnv(reference, **kwargs), RemusTrackingEnv(mirrored, **kwargs)
    obs_signs, action_signs = env.mirror_signs()
    assert obs_signs.shape == env.observation_space.shape and set(obs_signs) == {-1.0, 1.0}
    (x, y, psi), (u, v, r) = [15.3, 0.4, 1.2] if name == "RT1" else [-40.5, 0.6, 1.4], [1.2, 0.1, -0.05]
    obs, _ = env.reset(options={"eta": [x, y, psi], "phi": [u, v, r]})
    obs_m, _ = env_mirrored.reset(options={"eta": [x, -y, -psi], "phi": [u, -v, -r]})
    rng = np.random.default_rng(1)
    moved = 0
    for _ in range(300):
        np.testing.assert_allclose(obs_m, obs * obs_signs, atol=2e-5)
        moved += int(np.any(np.abs(obs[obs_signs < 0]) > 1e-3))
        action = rng.uniform(-1.0, 1.0, 2).astype(np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        obs_m, reward_m, terminated_m, truncated_m, info_m = env_mirrored.step(action * action_signs)
        assert reward_m == pytest.approx(reward, rel=1e-6, abs=1e-9)
        assert info_m["paper_reward"] == pytest.approx(info["paper_reward"], rel=1e-6, abs=1e-9)
        assert (terminated_m, truncated_m) == (terminated, truncated)
    assert moved == 300  # the flipped values are not all zero: the test sees the mirror
    # the same actions, not mirrored, give another trajectory
    env.reset(options={"eta": [x, y, psi], "phi": [u, v, r]})
    env_mirrored.reset(options={"eta": [x, -y, -psi], "phi": [u, -v, -r]})
    for _ in range(50):
        obs, *_ = env.step(np.array([0.5, 0.8], dtype=np.float32))
        obs_m, *_ = env_mirrored.step(np.array([0.5, 0.8], dtype=np.float32))
    assert not np.allclose(obs_m, obs * obs_signs, atol=1e-2)


def test_mirror_signs_refuse_the_papers_observation_and_a_current():
    with pytest.raises(ValueError, match="observation='tracking'"):
        RemusTrackingEnv("RT1").mirror_signs()
    with pytest.raises(ValueError, match="current"):
        RemusTrackingEnv("RT1", observation="tracking", current=0.3).mirror_signs()


def test_tracking_observation_by_hand():
    env = RemusTrackingEnv("RT1", observation="tracking", lookahead=(1, 10), position_scale=4.0)
    x, y, psi, u, v, r = 14.5, 0.3, 1.0, 1.3, -0.2, 0.1
    obs, _ = env.reset(options={"eta": [x, y, psi], "phi": [u, v, r]})
    c, s = math.cos(psi), math.sin(psi)
    expected = []
    for j in (0, 1, 10):
        dx, dy = rt1(0.1 * j) - np.array([x, y])
        expected += [(c * dx + s * dy) / 4.0, (-s * dx + c * dy) / 4.0]
    vx, vy = (rt1(0.1) - rt1(0.0)) / 0.1
    expected += [(c * vx + s * vy) / 2.0, (-s * vx + c * vy) / 2.0, u / 3.0, v, r]
    chi = math.atan2(vy, vx)
    expected += [math.cos(psi - chi), math.sin(psi - chi)]
    np.testing.assert_allclose(obs, np.clip(expected, -1, 1), atol=1e-6)
    far, _ = env.reset(options={"eta": [40.0, 0.3, psi], "phi": [u, v, r]})
    assert far[0] == -1.0 or far[1] == -1.0 or far[0] == 1.0 or far[1] == 1.0  # clipped into the Box


@pytest.mark.parametrize("cost_scale", [1.0, 10.0])
def test_log_reward_and_the_paper_units_in_info(cost_scale):
    paper = RemusTrackingEnv("RT2")
    log = RemusTrackingEnv("RT2", reward="log", cost_scale=cost_scale)
    for r_paper, info_paper, r_log, info in _side_by_side(paper, log, 4, _actions(100, seed=1)):
        assert info["paper_reward"] == r_paper == info_paper["paper_reward"]
        e, tau = info["tracking_error"], info["tau"]
        assert info["tracking_cost"] == pytest.approx(float(e @ e), rel=1e-12)
        assert info["effort_cost"] == pytest.approx(0.001 * float(tau @ tau), rel=1e-12)
        assert r_paper == pytest.approx(-(info["tracking_cost"] + info["effort_cost"]), rel=1e-12)
        assert r_log == pytest.approx(-math.log(1.0 + cost_scale * (info["tracking_cost"] + info["effort_cost"])), rel=1e-12)


@pytest.mark.parametrize("precision_scale", [0.2, 0.5])
def test_the_precision_term_is_bounded_steep_at_the_path_and_leaves_the_paper_units_alone(precision_scale):
    log = RemusTrackingEnv("RT1", reward="log")
    precise = RemusTrackingEnv("RT1", reward="log", precision_scale=precision_scale)
    for r_log, info_log, r_precise, info in _side_by_side(log, precise, 3, _actions(100, seed=4)):
        for key in ("paper_reward", "tracking_cost", "effort_cost"):
            assert info[key] == info_log[key]
        distance = float(np.linalg.norm(info["tracking_error"]))
        term = r_log - r_precise
        assert 0.0 <= term <= 1.0
        assert term == pytest.approx(1.0 - math.exp(-distance / precision_scale), rel=1e-9, abs=1e-12)
    # at the path eq. (15)'s e'e is flat; the term's slope is 1 / precision_scale per metre
    near = [1.0 - math.exp(-d / precision_scale) for d in (0.0, 0.01)]
    assert (near[1] - near[0]) / 0.01 == pytest.approx(1.0 / precision_scale, rel=0.03)


def test_the_precision_weight_scales_the_term_and_nothing_else():
    log = RemusTrackingEnv("RT1", reward="log", cost_scale=0.1)
    weighted = RemusTrackingEnv("RT1", reward="log", cost_scale=0.1, precision_scale=0.5, precision_weight=0.1)
    for r_log, info_log, r_weighted, info in _side_by_side(log, weighted, 5, _actions(100, seed=6)):
        for key in ("paper_reward", "tracking_cost", "effort_cost"):
            assert info[key] == info_log[key]
        distance = float(np.linalg.norm(info["tracking_error"]))
        assert r_log - r_weighted == pytest.approx(0.1 * (1.0 - math.exp(-distance / 0.5)), rel=1e-9, abs=1e-12)


def test_episode_totals_stay_in_paper_units_whatever_the_training_reward():
    class Replay:  # the same actions, whatever it is shown
        def __init__(self):
            self.actions = iter(_actions(1000, seed=2))

        def predict(self, obs, deterministic=True):
            return next(self.actions), None

    plain = run_episode(Replay(), RemusTrackingEnv("RT1", episode_steps=300), seed=5)
    tracking = run_episode(Replay(), RemusTrackingEnv("RT1", episode_steps=300, **TRACKING), seed=5)
    assert tracking.total_reward == plain.total_reward
    assert tracking.observations.shape == (300, 19)


def test_an_episode_splits_its_cost_and_measures_its_error_once_settled():
    from sb3_mpqdpg.rollout import EpisodeRecord

    # a straight reference along +y at 1 m/s; the vehicle 0.1 m behind it and 0.2 m to its left (-x) throughout
    t = np.arange(11) * 5.0
    reference = np.stack([np.zeros(11), t], axis=1)
    # after 3 m to the right in the first 20 s (the start's transient)
    error = np.array([[3.0, 0.0]] * 4 + [[-0.2, -0.1]] * 6)  # p - p_d
    state = np.zeros((11, 6))
    state[:, :2] = reference + np.vstack([error, error[-1]])
    costs = np.sum(error**2, axis=1)
    record = EpisodeRecord(t, state, reference, error, np.zeros((10, 2)), -(costs + 0.5), diverged=False)
    assert record.tracking_cost == pytest.approx(4 * 9.0 + 6 * 0.05, rel=1e-12)
    assert record.effort_cost == pytest.approx(10 * 0.5, rel=1e-12)
    settled = record.settled(after=20.0)
    assert settled == pytest.approx({"settled_rms_error": math.sqrt(0.05), "lag": 0.1, "offset": 0.2}, rel=1e-12)
    assert record.settled(after=0.0)["offset"] == pytest.approx((4 * -3.0 + 6 * 0.2) / 10, rel=1e-12)
    assert all(math.isnan(v) for v in record.settled(after=50.0).values())  # ended before it settled
    assert record.summary()["lag"] == pytest.approx(0.1)
    # the same error by 20-s window, over two episodes (the same one twice): 3 m right, then 0.1 m behind, 0.2 m left
    from sb3_mpqdpg.rollout import phases

    rows = phases([record, record], window=20.0)
    assert [(row["t_start"], row["t_end"]) for row in rows] == [(0.0, 20.0), (20.0, 40.0), (40.0, 60.0)]
    assert rows[0] == pytest.approx({"t_start": 0.0, "t_end": 20.0, "rms_error": 3.0, "lag": 0.0, "rms_lag": 0.0,
                                     "offset": -3.0, "rms_offset": 3.0, "tracking_cost": 36.0}, abs=1e-12)  # fmt: skip
    assert rows[2] == pytest.approx({"t_start": 40.0, "t_end": 60.0, "rms_error": math.sqrt(0.05), "lag": 0.1,
                                     "rms_lag": 0.1, "offset": 0.2, "rms_offset": 0.2, "tracking_cost": 0.1}, rel=1e-12)  # fmt: skip
    with pytest.raises(ValueError, match="window"):
        phases([record], window=0.0)
    # an episode's parts add up to eq. (15)'s total, as the env's info reports them step by step
    env = RemusTrackingEnv("RT1", episode_steps=200)
    env.reset(seed=3)
    tracking = effort = 0.0
    for action in _actions(200, seed=4):
        *_, info = env.step(action)
        tracking, effort = tracking + info["tracking_cost"], effort + info["effort_cost"]

    class Replay:
        def __init__(self):
            self.actions = iter(_actions(200, seed=4))

        def predict(self, obs, deterministic=True):
            return next(self.actions), None

    record = run_episode(Replay(), RemusTrackingEnv("RT1", episode_steps=200), seed=3)
    assert record.tracking_cost == pytest.approx(tracking, rel=1e-9)
    assert record.effort_cost == pytest.approx(effort, rel=1e-9)


def test_rt2_reference_velocity_feeds_forward():
    env = RemusTrackingEnv("RT2", observation="tracking")
    obs, _ = env.reset(options={"eta": [-40.0, 0.0, 0.0], "phi": [1.0, 0.0, 0.0]})  # heading +x
    vx, vy = (rt2(0.1) - rt2(0.0)) / 0.1
    assert obs[12] == pytest.approx(vx / 2.0, abs=1e-6) and obs[13] == pytest.approx(vy / 2.0, abs=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"observation": "absolute"}, "observation"),
        ({"reward": "exp"}, "reward"),
        ({"lookahead": (0, 5)}, "lookahead"),
        ({"lookahead": (1.5,)}, "lookahead"),
        ({"lookahead": ()}, "lookahead"),
        ({"lookahead": 5}, "lookahead"),
        ({"lookahead": (True,)}, "lookahead"),
        ({"position_scale": 0.0}, "position_scale"),
        ({"cost_scale": -1.0}, "cost_scale"),
        ({"cost_scale": math.inf}, "cost_scale"),
        ({"cost_scale": True}, "cost_scale"),
        ({"position_scale": True}, "position_scale"),
        ({"reward": "log", "precision_scale": 0.0}, "precision_scale"),
        ({"reward": "log", "precision_scale": math.nan}, "precision_scale"),
        ({"reward": "log", "precision_scale": True}, "precision_scale"),
        ({"precision_scale": 0.5}, "precision_scale"),  # a term of reward='log' only
        ({"reward": "log", "precision_scale": 0.5, "precision_weight": 0.0}, "precision_weight"),
        ({"reward": "log", "precision_scale": 0.5, "precision_weight": math.inf}, "precision_weight"),
        ({"reward": "log", "precision_weight": 0.1}, "precision_weight"),  # weighs the term: precision_scale too
        ({"observation": "tracking", "fine_scale": 0.0}, "fine_scale"),
        ({"observation": "tracking", "fine_scale": True}, "fine_scale"),
        ({"observation": "tracking", "integral_time": -2.0}, "integral_time"),
        ({"integral_time": 10.0}, "integral_time"),  # a channel of the tracking observation only
        ({"thrust_map": "quadratic"}, "thrust_map"),
        ({"action_repeat": 0}, "action_repeat"),
        ({"action_repeat": 1.5}, "action_repeat"),
        ({"action_repeat": True}, "action_repeat"),
        ({"residual": "pid"}, "residual"),
        ({"residual": "los-pid", "residual_scale": 0.0}, "residual_scale"),
        ({"residual": "los-pid", "residual_scale": math.nan}, "residual_scale"),
        ({"residual": "los-pid", "residual_scale": True}, "residual_scale"),
    ],
)
def test_bad_formulation_arguments_name_themselves(kwargs, named):
    with pytest.raises(ValueError, match=named):
        RemusTrackingEnv("RT1", **kwargs)


def test_envs_pickled_before_the_options_existed_still_step():
    env = RemusTrackingEnv("RT1")
    env.reset(seed=0)
    for name in ("observation", "reward_mode", "lookahead", "position_scale", "cost_scale"):
        del env.__dict__[name]  # as an env unpickled from an older run's random_state.pkl
    obs, reward, *_, info = env.step([10.0, 0.0])
    assert obs.shape == (10,) and reward == info["paper_reward"]


def test_evaluate_runs_a_saved_agent_on_its_own_env_options_beside_controllers_on_the_plain_env(tmp_path):
    import yaml

    from sb3_mpqdpg import MPQDPG
    from sb3_mpqdpg.evaluate import evaluate

    env_kwargs = {"observation": "tracking", "reward": "log", "episode_steps": 50}
    model = MPQDPG("MlpPolicy", RemusTrackingEnv("RT1", **env_kwargs), policy_kwargs={"net_arch": [8]}, seed=0, device="cpu")
    folder = tmp_path / "mpqdpg" / "RemusTracking-RT1-v0_1"
    (folder / "RemusTracking-RT1-v0").mkdir(parents=True)
    model.save(folder / "RemusTracking-RT1-v0.zip")
    (folder / "RemusTracking-RT1-v0" / "args.yml").write_text(
        yaml.safe_dump({"env_kwargs": {"observation": "tracking", "reward": "log"}})
    )
    zip_path = str(folder / "RemusTracking-RT1-v0.zip")
    results = evaluate([f"agent={zip_path}", "los-pid"], "RemusTracking-RT1-v0", 2, 0, out=None)
    agent, los_pid = results["agent"], results["los-pid"]
    assert agent[0].observations.shape[1] == 19 and los_pid[0].observations.shape[1] == 10
    by_hand = run_episode(model, RemusTrackingEnv("RT1", observation="tracking", reward="log"), seed=1)
    assert agent[1].total_reward == by_hand.total_reward
    plain = RemusTrackingEnv("RT1")  # the agent's inputs replayed on the plain env: eq. (15)'s total, to the digit
    plain.reset(seed=1)
    assert sum(plain.step(tau)[1] for tau in agent[1].tau) == pytest.approx(agent[1].total_reward, rel=1e-12)
    (folder / "RemusTracking-RT1-v0" / "args.yml").unlink()
    with pytest.raises(ValueError, match=r"args\.yml"):
        evaluate([zip_path], "RemusTracking-RT1-v0", 1, 0, out=None)


def _saved_random_agent(folder, **reference_options):
    """A small MPQ-DPG model saved in trained_agents/'s layout, with its env options (the tracking formulation and
    ``reference_options``) in args.yml."""
    import yaml

    from sb3_mpqdpg import MPQDPG

    env_kwargs = {"observation": "tracking", "reward": "log", **reference_options}
    model = MPQDPG("MlpPolicy", RemusTrackingEnv("random", episode_steps=50, **env_kwargs), policy_kwargs={"net_arch": [8]},
                   seed=0, device="cpu")  # fmt: skip
    (folder / "RemusTracking-Random-v0").mkdir(parents=True)
    model.save(folder / "RemusTracking-Random-v0.zip")
    (folder / "RemusTracking-Random-v0" / "args.yml").write_text(yaml.safe_dump({"env_kwargs": env_kwargs}))
    return str(folder / "RemusTracking-Random-v0.zip")


def test_evaluate_on_random_references_gives_every_controller_the_agents_references(tmp_path):
    import gymnasium as gym

    from sb3_mpqdpg.evaluate import evaluate

    curvature = {"random_min_radius": 6.5, "random_radius_law": "curvature", "random_start_heading": 1.0}
    agent_zip = _saved_random_agent(tmp_path / "a", **curvature)
    results = evaluate([f"agent={agent_zip}", "los-pid"], "RemusTracking-Random-v0", 4, 0, out=None)
    plain = gym.make("RemusTracking-Random-v0").unwrapped
    differs = 0
    for i, (agent, los_pid) in enumerate(zip(results["agent"], results["los-pid"], strict=True)):
        np.testing.assert_array_equal(agent.reference, los_pid.reference)
        np.testing.assert_array_equal(agent.state[0], los_pid.state[0])
        plain.reset(seed=i)
        differs += not np.allclose(plain.reference_position(50.0), agent.reference[500])
    assert differs >= 1  # the plain env draws other references from the same seeds: the options did reach LOS-PID
    other = _saved_random_agent(tmp_path / "b")  # the env's defaults: other references
    with pytest.raises(ValueError, match="different random references"):
        evaluate([agent_zip, f"other={other}"], "RemusTracking-Random-v0", 1, 0, out=None)
    evaluate([agent_zip, f"other={other}"], "RemusTracking-RT1-v0", 1, 0, out=None)  # RT1: one reference for all


def test_fine_and_integral_channels_by_hand():
    env = RemusTrackingEnv("RT1", observation="tracking", lookahead=(1,), fine_scale=0.5, integral_time=2.0)
    assert env.observation_space.shape == (2 * 2 + 7 + 2 + 2,)
    obs, _ = env.reset(options={"eta": [15.2, 0.1, 1.5], "phi": [1.2, 0.0, 0.0]})
    integral = rt1(0.0) - np.array([15.2, 0.1])
    a = math.exp(-0.1 / 2.0)
    for k, action in enumerate(_actions(30, seed=3)):
        x, y, psi = env.state[:3]
        c, s = math.cos(psi), math.sin(psi)
        error = rt1(0.1 * k) - np.array([x, y])
        np.testing.assert_allclose(
            obs[4:6], np.clip([(c * error[0] + s * error[1]) / 0.5, (-s * error[0] + c * error[1]) / 0.5], -1, 1), atol=1e-6
        )
        np.testing.assert_allclose(
            obs[6:8], np.clip([c * integral[0] + s * integral[1], -s * integral[0] + c * integral[1]], -1, 1), atol=1e-6
        )
        obs, *_ = env.step(action)
        integral = a * integral + (1 - a) * (rt1(0.1 * (k + 1)) - env.state[:2])


@pytest.mark.parametrize("thrust_bounds", [(-86.0, 86.0), (-20.0, 60.0), (0.0, 86.0)])
def test_cubic_thrust_map_applies_the_cube_of_the_command_and_charges_the_thrust(thrust_bounds):
    low, high = thrust_bounds
    env = RemusTrackingEnv("RT1", thrust_bounds=thrust_bounds, thrust_map="cubic", **TRACKING)
    plain = RemusTrackingEnv("RT1", thrust_bounds=thrust_bounds, **TRACKING)
    for command in (0.5 * high, high, 2.0 * high, 0.5 * low, low, 0.0):
        thrust = min(max(command, low), high)
        thrust = high * (thrust / high) ** 3 if thrust >= 0 else low * (thrust / low) ** 3
        env.reset(seed=3)
        plain.reset(seed=3)
        *_, info = env.step([command, 0.1])
        *_, expected = plain.step([thrust, 0.1])
        assert info["tau"][0] == pytest.approx(thrust, rel=1e-12, abs=1e-12)
        assert info["paper_reward"] == pytest.approx(expected["paper_reward"], rel=1e-12)
        np.testing.assert_allclose(info["state"], expected["state"], rtol=1e-12, atol=1e-12)
        assert env.thrust_command(thrust) == pytest.approx(min(max(command, low), high), rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("name", ["RT1", "RT2"])
def test_controllers_track_the_same_under_either_thrust_map(name):
    from envs.controllers import make_controller
    from sb3_mpqdpg.rollout import run_episodes

    starts = [(seed, None) for seed in range(3)]
    totals = {}
    for thrust_map in ("linear", "cubic"):
        env = RemusTrackingEnv(name, episode_steps=300, thrust_map=thrust_map, **TRACKING)
        records = run_episodes(make_controller("los-pid", env), env, starts)  # side by side
        records.append(run_episode(make_controller("pidnn", env), env, seed=0))  # one at a time
        totals[thrust_map] = [record.total_reward for record in records]
        thrusts = records[0].tau[:, 0]
    # actions are float32 (SB3's): a command's rounding is three times the thrust's in the cube, ~2e-7 a step
    np.testing.assert_allclose(totals["cubic"], totals["linear"], rtol=1e-6)
    assert thrusts.max() > 1.0  # the cubic env received commands, the vehicle felt the controller's thrust


@pytest.mark.parametrize(("repeat", "episode_steps"), [(2, 40), (3, 40)])
def test_a_held_action_is_that_action_sent_for_each_of_its_periods(repeat, episode_steps):
    held = RemusTrackingEnv("RT1", action_repeat=repeat, episode_steps=episode_steps, **TRACKING)
    plain = RemusTrackingEnv("RT1", episode_steps=episode_steps, **TRACKING)
    assert held.decision_steps == math.ceil(episode_steps / repeat)
    held.reset(seed=4)
    plain.reset(seed=4)
    steps, done = 0, False
    for action in _actions(held.decision_steps, seed=1):
        obs, reward, terminated, truncated, info = held.step(action)
        steps += 1
        periods = []
        for _ in range(repeat):
            plain_obs, plain_reward, plain_terminated, plain_truncated, plain_info = plain.step(action)
            periods.append((plain_reward, plain_info))
            if plain_terminated or plain_truncated:
                break
        np.testing.assert_array_equal(obs, plain_obs)
        assert (terminated, truncated) == (plain_terminated, plain_truncated)
        assert len(info["periods"]) == len(periods)  # the last step is short where the periods do not divide
        assert reward == pytest.approx(sum(r for r, _ in periods), rel=1e-12)
        for key in ("paper_reward", "tracking_cost", "effort_cost"):
            assert info[key] == pytest.approx(sum(i[key] for _, i in periods), rel=1e-12)
        np.testing.assert_array_equal(info["state"], plain_info["state"])
        done = terminated or truncated
        if done:
            break
    assert done and truncated and steps == held.decision_steps


def test_an_episode_of_held_actions_is_recorded_period_by_period_in_paper_units():
    class Constant:  # the same action at every step: the held env's episode is the plain env's
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            return np.array([6.0, 0.02]), None

    held = run_episode(Constant(), RemusTrackingEnv("RT2", action_repeat=4, episode_steps=300, **TRACKING), seed=2)
    plain = run_episode(Constant(), RemusTrackingEnv("RT2", episode_steps=300, **TRACKING), seed=2)
    assert held.tracking_error.shape == plain.tracking_error.shape == (300, 2)
    assert held.total_reward == pytest.approx(plain.total_reward, rel=1e-12)
    assert held.summary() == pytest.approx(plain.summary(), rel=1e-12)
    np.testing.assert_array_equal(held.state, plain.state)


@pytest.mark.parametrize(("name", "repeat"), [("RT1", 1), ("RT2", 1), ("RT1", 3)])
def test_a_zero_residual_is_the_controller_itself(name, repeat):
    from envs.controllers import LOSPID

    plain = RemusTrackingEnv(name, episode_steps=300, **TRACKING)
    residual = RemusTrackingEnv(name, episode_steps=300, residual="los-pid", residual_scale=0.3, action_repeat=repeat,
                                **TRACKING)  # fmt: skip
    assert residual.observation_space.shape == (21,)
    controller = LOSPID(plain)
    obs, _ = plain.reset(seed=5)
    residual_obs, _ = residual.reset(seed=5)
    np.testing.assert_array_equal(residual_obs[:-2], obs)
    plain_total, residual_total, done = 0.0, 0.0, False
    while not done:
        residual_obs, _, terminated, truncated, info = residual.step(np.zeros(2))
        residual_total += info["paper_reward"]
        done = terminated or truncated
        for period in step_periods(info):
            action, _ = controller.predict(obs)
            np.testing.assert_array_equal(period["base_action"], action)
            obs, _, _, _, plain_info = plain.step(action)
            plain_total += plain_info["paper_reward"]
            np.testing.assert_array_equal(period["state"], plain_info["state"])
    np.testing.assert_array_equal(residual_obs[:-2], obs)
    assert residual_total == pytest.approx(plain_total, rel=1e-12) and plain.time == residual.time == 30.0


def test_a_residual_moves_the_controllers_action_by_its_scale_within_the_saturation():
    env = RemusTrackingEnv("RT2", residual="los-pid", residual_scale=0.5, **TRACKING)
    obs, _ = env.reset(seed=1)
    low, high = env.action_space.low, env.action_space.high
    for action in _actions(50, seed=3):
        obs, _, _, _, info = env.step(action)
        base = info["base_action"]
        np.testing.assert_allclose(info["tau"], np.clip(base + 0.5 * action, low, high), rtol=1e-7)  # float32 bounds
        assert np.all(np.abs(obs) <= 1.0)
    # the observation's last two values: the controller's action at the new state over the bounds
    _, _, _, _, info = env.step(np.zeros(2))
    np.testing.assert_allclose(obs[-2:], np.clip((2 * info["base_action"] - (high + low)) / (high - low), -1, 1),
                               rtol=1e-6)  # fmt: skip
