"""Behaviour of the RemusTracking environment."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import envs
from envs import MAX_RUDDER, MAX_THRUST, RemusTrackingEnv
from envs.remus import integrate

from envs.trajectories import PAPER_FIXED_START as PAPER_START


@pytest.mark.parametrize("env_id", envs.ENV_IDS)
def test_checkers_pass(env_id):
    env = gym.make(env_id)
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped, warn=False)


def test_registered_ids_and_spaces():
    import sb3_mpqdpg  # noqa: F401  (registers too)

    assert gym.make("RemusTracking-v0").unwrapped.trajectory_name == "RT1"
    assert gym.make("RemusTracking-v0", trajectory="RT2").unwrapped.trajectory_name == "RT2"
    env = gym.make("RemusTracking-RT2-v0")
    np.testing.assert_allclose(env.action_space.high, [86.0, math.radians(13.6)], rtol=1e-6)
    np.testing.assert_allclose(env.action_space.low, [-86.0, -math.radians(13.6)], rtol=1e-6)
    assert env.observation_space.shape == (10,)
    assert np.all(env.observation_space.low == -1) and np.all(env.observation_space.high == 1)


@pytest.mark.parametrize("trajectory", ["RT1", "RT2"])
def test_random_episode_reward_is_eq_15_and_observations_stay_in_bounds(trajectory):
    env = RemusTrackingEnv(trajectory)
    obs, info = env.reset(seed=3)
    assert np.all(np.abs(obs) <= 1.0)
    steps, truncated, terminated = 0, False, False
    prev_state = info["state"]
    k = 0
    while not (truncated or terminated):
        action = env.action_space.sample() * 1.3  # some beyond the bounds: saturated
        obs, reward, terminated, truncated, info = env.step(action)
        e, tau = info["tracking_error"], info["tau"]
        assert reward == pytest.approx(-(e @ e + tau @ (0.001 * np.eye(2)) @ tau), rel=1e-12)
        # e_k is the error of the state the action was taken in, against d(k Ts)
        np.testing.assert_allclose(e, prev_state[:2] - env.reference(k * 0.1), atol=1e-12)
        # eq. (4): the applied input is the action clipped to +-86 N, +-13.6 deg (what could break: a clip left out)
        np.testing.assert_allclose(tau, np.clip(action, [-86.0, -math.radians(13.6)], [86.0, math.radians(13.6)]), atol=1e-6)
        assert np.all(np.abs(obs) <= 1.0) and np.all(np.isfinite(obs))
        assert -math.pi <= info["state"][2] <= math.pi
        prev_state = info["state"]
        steps += 1
        k += 1
    assert steps == 1000 and truncated and not terminated
    assert info["t"] == pytest.approx(100.0)


#: the documented normalisation bounds (docs/environment.md): positions over the trajectory's box, psi over
#: +-pi, u over +-8 m/s, v and r over +-2
BOUNDS = {"RT1": ((-30.0, 30.0), (-30.0, 30.0)), "RT2": ((-60.0, 60.0), (-30.0, 30.0))}


@pytest.mark.parametrize("trajectory", ["RT1", "RT2"])
def test_observation_is_eq_11_normalised_over_the_documented_bounds_and_clipped(trajectory):
    env = RemusTrackingEnv(trajectory)
    obs, info = env.reset(seed=0)
    (xl, xh), (yl, yh) = BOUNDS[trajectory]
    low = np.array([xl, yl, -math.pi, -8.0, -2.0, -2.0, xl, yl, xl, yl])
    high = np.array([xh, yh, math.pi, 8.0, 2.0, 2.0, xh, yh, xh, yh])
    reference = envs.rt1 if trajectory == "RT1" else envs.rt2
    raw = np.concatenate([info["state"], reference(0.0), reference(0.1)])
    np.testing.assert_allclose(obs, 2 * (raw - low) / (high - low) - 1, rtol=1e-6, atol=1e-6)
    # outside the box: clipped to the Box's edge, the other values as they are
    far, info = env.reset(options={"eta": [xh + 15.0, yl - 3.0, 0.5], "phi": [9.5, -0.1, 0.05]})
    assert far[0] == 1.0 and far[1] == -1.0 and far[3] == 1.0
    assert far[2] == pytest.approx(0.5 / math.pi) and far[4] == pytest.approx(-0.05) and far[5] == pytest.approx(0.025)
    assert far.dtype == np.float32


def test_reward_charges_the_cross_term_of_a_non_diagonal_H():
    H = np.array([[0.002, 0.01], [0.01, 0.3]])
    env = RemusTrackingEnv("RT1", H=H)
    env.reset(options={"eta": [15.0, 0.5, 1.5], "phi": [1.2, 0.0, 0.0]})
    thrust, rudder = 40.0, -0.2
    _, reward, _, _, step = env.step(np.array([thrust, rudder]))
    e = np.array([15.0, 0.5]) - envs.rt1(0.0)
    expected = e @ e + 0.002 * thrust**2 + 2 * 0.01 * thrust * rudder + 0.3 * rudder**2  # tau' H tau, written out
    assert reward == pytest.approx(-expected, rel=1e-12)
    assert step["effort_cost"] == pytest.approx(0.002 * thrust**2 + 2 * 0.01 * thrust * rudder + 0.3 * rudder**2)
    with pytest.raises(ValueError, match="symmetric"):
        RemusTrackingEnv("RT1", H=np.array([[0.001, 0.01], [0.0, 0.001]]))


def test_rt1_and_rt2_are_section_vs_formulas():
    for t in (0.0, 3.7, 25.0, 61.3, 100.0):
        radius = 15.0 - 0.1 * t
        np.testing.assert_allclose(
            envs.rt1(t), [radius * math.cos(math.pi * t / 20), radius * math.sin(math.pi * t / 20)], atol=1e-12
        )
        np.testing.assert_allclose(envs.rt2(t), [0.8 * t - 40.0, 10.0 * math.sin(math.pi * t / 25)], atol=1e-12)
    env = RemusTrackingEnv("RT2")
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.zeros(2))
    np.testing.assert_allclose(info["reference"], [0.8 * 0.1 - 40.0, 10.0 * math.sin(math.pi * 0.1 / 25)])


def test_same_seed_same_episode_and_paper_initial_ranges():
    def rollout(seed):
        env = RemusTrackingEnv("RT2")
        env.action_space.seed(seed)
        obs, info = env.reset(seed=seed)
        out = [obs]
        for _ in range(50):
            out.append(env.step(env.action_space.sample())[0])
        return info["state"], np.array(out)

    s1, a = rollout(7)
    _s2, b = rollout(7)
    s3, c = rollout(8)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    for s in (s1, s3):
        assert -41 <= s[0] <= -39 and -1 <= s[1] <= 1 and math.pi / 4 <= s[2] <= 3 * math.pi / 4
        assert 1 <= s[3] <= 1.5 and -0.3 <= s[4] <= 0.3 and -0.2 <= s[5] <= 0.2


def test_reset_options_fix_the_initial_state():
    env = RemusTrackingEnv("RT1")
    _, info = env.reset(seed=0, options=PAPER_START)
    np.testing.assert_allclose(info["state"], [16.0, -1.0, math.pi / 3, 1.0, 0.1, 0.0])
    _, info = env.reset(seed=0, options={"phi": [2.0, 0.0, 0.0]})
    np.testing.assert_allclose(info["state"][3:], [2.0, 0.0, 0.0])
    assert 14 <= info["state"][0] <= 16
    with pytest.raises(ValueError, match="eta"):
        env.reset(options={"eta": [1.0, 2.0]})
    with pytest.raises(ValueError, match="unknown"):
        env.reset(options={"velocity": [1.0, 2.0, 3.0]})


def test_step_follows_the_model_and_saturates():
    env = RemusTrackingEnv("RT1", integrator="euler", substeps=1)
    _, info = env.reset(seed=0, options=PAPER_START)
    _, _, _, _, info2 = env.step([500.0, -2.0])
    expected = integrate(info["state"], (MAX_THRUST, -MAX_RUDDER), 0.1, method="euler", substeps=1)
    np.testing.assert_allclose(info2["state"], expected, rtol=1e-15)
    np.testing.assert_allclose(info2["tau"], [MAX_THRUST, -MAX_RUDDER])


def test_non_finite_action_raises():
    env = RemusTrackingEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step([np.nan, 0.0])
    with pytest.raises(ValueError, match="2 values"):
        env.step([1.0, 0.0, 0.0])


def test_divergence_terminates_without_nan():
    # the paper's single Euler step at 0.1 s diverges under full thrust and full rudder
    env = RemusTrackingEnv("RT1", integrator="euler", substeps=1)
    env.reset(seed=0)
    terminated = False
    with np.errstate(all="ignore"):
        for _ in range(1000):
            obs, reward, terminated, truncated, info = env.step([MAX_THRUST, MAX_RUDDER])
            assert np.all(np.isfinite(obs)) and math.isfinite(reward)
            if terminated:
                break
    assert terminated and info["diverged"] and not truncated


def test_forward_only_thrust_and_custom_options():
    env = RemusTrackingEnv("RT2", thrust_bounds=(0.0, 86.0), Ts=0.05, episode_steps=20, H=np.diag([0.01, 1.0]))
    assert env.action_space.low[0] == 0.0
    env.reset(seed=0)
    for _k in range(20):
        _, reward, _terminated, truncated, info = env.step([-50.0, 0.1])
        assert info["tau"][0] == 0.0
        e = info["tracking_error"]
        assert reward == pytest.approx(-(e @ e + 1.0 * 0.1**2))
    assert truncated and info["t"] == pytest.approx(1.0)


def test_custom_trajectory_and_its_validation():
    def line(t):
        return np.array([t, 2.0])

    env = RemusTrackingEnv(line, episode_steps=100)
    _, info = env.reset(seed=0)
    assert -1 <= info["state"][0] <= 1 and 1 <= info["state"][1] <= 3
    (xl, xh), (_yl, _yh) = env.position_bounds
    assert xl == pytest.approx(-20.0) and xh == pytest.approx(10.1 + 20.0)
    with pytest.raises(ValueError, match="shape"):
        RemusTrackingEnv(lambda t: np.array([t, t, t]))
    with pytest.raises(ValueError, match="finite"):
        RemusTrackingEnv(lambda t: np.array([1.0 / (t - 0.5) if t != 0.5 else np.inf, 0.0]))
    with pytest.raises(ValueError, match="trajectory"):
        RemusTrackingEnv("RT3")


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"Ts": 0.0}, "Ts"),
        ({"episode_steps": 0}, "episode_steps"),
        ({"H": -1.0}, "H"),
        ({"H": np.ones((3, 3))}, "H"),
        ({"thrust_bounds": (10.0, -10.0)}, "thrust_bounds"),
        ({"max_rudder": -0.1}, "max_rudder"),
        ({"integrator": "rk45"}, "integrator"),
        ({"substeps": 0}, "substeps"),
        ({"initial_state_ranges": {"x": (2.0, 1.0)}}, "initial_state_ranges"),
        ({"initial_state_ranges": {"z": (0.0, 1.0)}}, "initial_state_ranges"),
        ({"position_bounds": ((1.0, 0.0), (0.0, 1.0))}, "position_bounds"),
        ({"render_mode": "ansi"}, "render_mode"),
    ],
)
def test_bad_arguments_name_themselves(kwargs, name):
    with pytest.raises(ValueError, match=name):
        RemusTrackingEnv(**kwargs)


def test_render_rgb_array():
    env = RemusTrackingEnv(render_mode="rgb_array", episode_steps=10)
    env.reset(seed=0)
    for _ in range(10):
        env.step([20.0, 0.0])
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    assert frame.std() > 0
    env.close()


def test_sb3_ddpg_runs_on_the_registered_id():
    import sb3_mpqdpg  # noqa: F401
    from stable_baselines3 import DDPG

    model = DDPG("MlpPolicy", "RemusTracking-RT1-v0", learning_starts=20, policy_kwargs={"net_arch": [8]}, seed=0)
    before = [p.detach().clone() for p in model.actor.parameters()]
    model.learn(60)
    assert model.num_timesteps == 60 and model.replay_buffer.size() == 60
    assert model._n_updates == 40  # one gradient step a transition after the 20 random ones
    assert any(not (a == b).all() for a, b in zip(before, model.actor.parameters(), strict=True))
    rewards = model.replay_buffer.rewards[:60, 0]
    assert np.all(rewards < 0) and np.all(np.isfinite(rewards))  # eq. (15), a cost, as SB3 stores it


def test_vectorised_envs_with_the_module_id_form():
    """``make_vec_env("envs:RemusTracking-RT1-v0")`` imports the package that registers the id, also in
    SubprocVecEnv's worker processes, and the envs keep their options."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    kwargs = {"observation": "tracking", "episode_steps": 20}
    vec = make_vec_env("envs:RemusTracking-RT1-v0", n_envs=2, seed=0, env_kwargs=kwargs, vec_env_cls=SubprocVecEnv)
    try:
        obs = vec.reset()
        assert obs.shape == (2, 19) and not np.allclose(obs[0], obs[1])  # two seeds, two starts
        for _ in range(20):
            obs, _rewards, dones, infos = vec.step(np.zeros((2, 2), dtype=np.float32))
        assert dones.all() and all("paper_reward" in info for info in infos)  # 20 steps: truncated together
    finally:
        vec.close()
