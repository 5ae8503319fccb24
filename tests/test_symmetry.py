"""Training on the task's mirror symmetry (ours): the mirrored replay buffer and its configuration."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import TD3
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.vec_env import DummyVecEnv

import sb3_mpqdpg  # noqa: F401  (registers the env ids)
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.common.symmetry import MirroredReplayBuffer, mirrored_replay_buffer
from sb3_mpqdpg.zoo import _with_noise_dt, load_hyperparams

CONFIGS = Path(__file__).resolve().parents[1] / "zoo_configs"
TRACKING = {"observation": "tracking", "reward": "log"}


def _filled(env, probability, n=300):
    """A mirrored and a plain buffer holding the same ``n`` transitions of ``env`` under random actions."""
    obs_signs, action_signs = env.unwrapped.mirror_signs()
    args = (1000, env.observation_space, env.action_space)
    mirrored = MirroredReplayBuffer(*args, device="cpu", observation_signs=obs_signs, action_signs=action_signs,
                                    mirror_probability=probability)  # fmt: skip
    plain = ReplayBuffer(*args, device="cpu")
    rng = np.random.default_rng(0)
    obs, _ = env.reset(seed=0)
    for _ in range(n):
        action = rng.uniform(-1, 1, 2).astype(np.float32)
        next_obs, reward, terminated, _, info = env.step(action)
        for buffer in (mirrored, plain):
            buffer.add(obs[None], next_obs[None], action[None], np.array([reward]), np.array([terminated]), [info])
        obs = next_obs
    return mirrored, plain, obs_signs, action_signs


@pytest.mark.parametrize("probability", [0.0, 0.5, 1.0])
def test_a_sampled_transition_is_the_stored_one_or_its_mirror_image_in_proportion(probability):
    mirrored, plain, obs_signs, action_signs = _filled(gym.make("RemusTracking-RT2-v0", **TRACKING), probability)
    np.random.seed(3)
    got = mirrored.sample(4000)
    np.random.seed(3)  # the same transitions: the indices are drawn first
    stored = plain.sample(4000)
    same = (got.observations == stored.observations).all(dim=1).numpy()
    flipped = np.isclose(got.observations.numpy(), stored.observations.numpy() * obs_signs).all(axis=1)
    flipped &= ~same  # a row that reads the same either way is not counted as mirrored
    assert np.all(same | flipped)
    rows = flipped.astype(bool)
    np.testing.assert_array_equal(got.next_observations.numpy()[rows], stored.next_observations.numpy()[rows] * obs_signs)
    np.testing.assert_array_equal(got.actions.numpy()[rows], stored.actions.numpy()[rows] * action_signs)
    np.testing.assert_array_equal(got.next_observations.numpy()[~rows], stored.next_observations.numpy()[~rows])
    np.testing.assert_array_equal(got.rewards.numpy(), stored.rewards.numpy())  # the mirror costs the same
    np.testing.assert_array_equal(got.dones.numpy(), stored.dones.numpy())
    assert abs(rows.mean() - probability) < 0.03


def test_bad_signs_and_probabilities_are_refused_by_name():
    env = gym.make("RemusTracking-RT1-v0", **TRACKING)
    obs_signs, action_signs = env.unwrapped.mirror_signs()
    args = (100, env.observation_space, env.action_space)
    with pytest.raises(ValueError, match="observation_signs"):
        MirroredReplayBuffer(*args, observation_signs=obs_signs[:-1], action_signs=action_signs)
    with pytest.raises(ValueError, match="action_signs"):
        MirroredReplayBuffer(*args, observation_signs=obs_signs, action_signs=[1.0, 0.5])
    for bad in (1.5, -0.1, True, "half"):
        with pytest.raises(ValueError, match="mirror_probability"):
            MirroredReplayBuffer(*args, observation_signs=obs_signs, action_signs=action_signs, mirror_probability=bad)
    with pytest.raises(ValueError, match="mirror_signs"):
        mirrored_replay_buffer(gym.make("Pendulum-v1"))
    with pytest.raises(ValueError, match="mirror_signs"):
        mirrored_replay_buffer(DummyVecEnv([lambda: gym.make("Pendulum-v1")]))
    with pytest.raises(ValueError, match="observation='tracking'"):
        mirrored_replay_buffer(gym.make("RemusTracking-RT1-v0"))
    with pytest.raises(ValueError, match="mirror_probability needs the env"):
        load_hyperparams(CONFIGS / "mpqdpg.yml", "RemusTracking-RT1-v0", 2, {"mirror_probability": 0.5})


@pytest.mark.parametrize("algo", [MPQDPG, TD3])
def test_mirror_probability_in_a_config_gives_any_algorithm_the_mirrored_buffer_and_it_survives_a_save(algo, tmp_path):
    env = gym.make("RemusTracking-RT1-v0", **TRACKING)
    conf = "mpqdpg.yml" if algo is MPQDPG else "td3.yml"
    params = load_hyperparams(CONFIGS / conf, "RemusTracking-RT1-v0", 2, {"mirror_probability": 0.5}, env=env)
    assert params["replay_buffer_class"] is MirroredReplayBuffer
    params.update(policy_kwargs={"net_arch": [16, 16]}, learning_starts=50)
    model = algo("MlpPolicy", env, seed=0, device="cpu", **params)
    model.learn(120)
    buffer = model.replay_buffer
    assert isinstance(buffer, MirroredReplayBuffer) and buffer.mirror_probability == 0.5
    np.testing.assert_array_equal(buffer.observation_signs, env.unwrapped.mirror_signs()[0])
    model.save_replay_buffer(tmp_path / "buffer")
    model.save(tmp_path / "model")
    loaded = algo.load(tmp_path / "model", env=env, device="cpu")
    loaded.load_replay_buffer(tmp_path / "buffer")
    assert isinstance(loaded.replay_buffer, MirroredReplayBuffer) and loaded.replay_buffer.pos == buffer.pos
    loaded.learn(20, reset_num_timesteps=False)  # trains on, mirrored


def test_the_zoo_route_builds_the_mirrored_buffer_from_the_vec_env():
    from stable_baselines3.common.env_util import make_vec_env

    venv = make_vec_env("RemusTracking-RT1-v0", n_envs=1, env_kwargs=TRACKING)
    built = _with_noise_dt(lambda self, h, s, e: h)  # rl_zoo3's own preprocessing, as a no-op
    params = built(None, {"mirror_probability": 0.25}, {}, venv)
    assert params["replay_buffer_class"] is MirroredReplayBuffer
    assert params["replay_buffer_kwargs"]["mirror_probability"] == 0.25
    assert "mirror_probability" not in params
