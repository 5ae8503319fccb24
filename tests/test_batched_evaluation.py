"""Evaluation in one batched rollout: the starts side by side give each start the sequential path's episode."""

import math

import gymnasium as gym
import numpy as np
import pytest

import sb3_mpqdpg  # noqa: F401
from envs.trajectories import FIXED_STARTS, PAPER_FIXED_START
from sb3_mpqdpg import MPQDPG
from envs.controllers import LOSPID, NMPC, PIDNN, RBFNN
from sb3_mpqdpg.evaluate import evaluate, parse_start
from sb3_mpqdpg.rollout import run_episode, run_episodes

#: a start past the envelope (15 m/s, 10 rad/s) that drag cannot bring back within a step: the episode ends at
#: its first step, inside the batch
DIVERGING = {"eta": [15.0, 0.0, 1.5], "phi": [40.0, 0.0, 12.0]}
PIDNN_WEIGHTS = np.array([1.0, 0.1, 0.05, 2.0, 0.2, 0.1])  # given, so no PSO runs


def starts_of(trajectory):
    fixed = FIXED_STARTS[trajectory]
    return [(0, None), (1, None), (2, fixed), (3, None), (4, DIVERGING), (5, {"phi": [1.3, 0.1, -0.1]}), (6, None)]


def assert_same(sequential, batched, rel, atol=1e-9):
    assert len(sequential) == len(batched)
    for a, b in zip(sequential, batched, strict=True):
        assert a.diverged == b.diverged and len(a.rewards) == len(b.rewards)
        assert b.total_reward == pytest.approx(a.total_reward, rel=rel)
        np.testing.assert_allclose(b.state, a.state, rtol=rel, atol=atol)


@pytest.mark.parametrize("trajectory", ["RT1", "RT2"])
@pytest.mark.parametrize("make", [LOSPID, RBFNN, lambda env: PIDNN(env, weights=PIDNN_WEIGHTS)])
def test_classical_controllers_batched_give_the_sequential_episodes(trajectory, make):
    env = gym.make(f"RemusTracking-{trajectory}-v0", episode_steps=300)
    starts = starts_of(trajectory)
    sequential = [run_episode(make(env), env, seed=seed, options=options) for seed, options in starts]
    batched = run_episodes(make(env), env, starts)
    assert_same(sequential, batched, rel=1e-9)
    assert batched[4].diverged and len(batched[4].rewards) < 5  # the diverging start left the batch early
    assert not any(r.diverged for i, r in enumerate(batched) if i != 4)


def test_lospid_vectorised_law_is_its_scalar_law():
    env = gym.make("RemusTracking-RT2-v0")
    controller = LOSPID(env)
    rng = np.random.default_rng(0)
    states = np.column_stack([rng.uniform(-50, 50, (64, 2)), rng.uniform(-math.pi, math.pi, 64),
                              rng.uniform(-1, 3, 64), rng.uniform(-0.5, 0.5, 64), rng.uniform(-1, 1, 64)])  # fmt: skip
    d, vd, ad = controller.reference(12.3)
    many = controller.control_many(12.3, states, *(np.repeat(x[None], 64, axis=0) for x in (d, vd, ad)))
    for state, action in zip(states, many, strict=True):
        np.testing.assert_allclose(controller.control(12.3, state), action, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("trajectory", ["RT1", "RT2"])
def test_a_learned_agent_batched_gives_the_sequential_episodes_to_1e_6(trajectory):
    env = gym.make(f"RemusTracking-{trajectory}-v0", observation="tracking", episode_steps=300)
    model = MPQDPG("MlpPolicy", env, n_actors=4, n_critics=4, policy_kwargs={"net_arch": [64, 48]}, seed=0, device="cpu")
    starts = starts_of(trajectory)
    sequential = [run_episode(model, env, seed=seed, options=options) for seed, options in starts]
    batched = run_episodes(model, env, starts)
    assert_same(sequential, batched, rel=1e-6, atol=1e-6)  # float32 products: the states agree to ~1e-8 m
    assert batched[4].diverged and not batched[0].diverged


def test_nmpc_runs_its_starts_one_after_another():
    env = gym.make("RemusTracking-RT1-v0", episode_steps=15)
    starts = [(0, None), (1, PAPER_FIXED_START)]
    sequential = [run_episode(NMPC(env, horizon=5), env, seed=s, options=o) for s, o in starts]
    assert NMPC(env, horizon=5).batched([env]) is None
    assert_same(sequential, run_episodes(NMPC(env, horizon=5), env, starts), rel=1e-12)


@pytest.mark.parametrize("start", [None, "paper", "-40,0,1.5707963,1.25,0,0"])
def test_evaluate_gives_the_sequential_totals_for_every_start_form(start):
    env_id = "RemusTracking-RT2-v0"
    options = None if start is None else parse_start(start)
    results = evaluate(["los-pid", "rbf-nn"], env_id, episodes=3, seed=7, start=options, out=None)
    env = gym.make(env_id)
    for name, make in (("los-pid", LOSPID), ("rbf-nn", RBFNN)):
        sequential = [run_episode(make(env), env, seed=7 + i, options=options) for i in range(3)]
        assert_same(sequential, results[name], rel=1e-9)


def test_the_batched_predict_is_predict_to_the_bit():
    from stable_baselines3 import DDPG, TD3

    from sb3_mpqdpg.rollout import _batch_predict

    env = gym.make("RemusTracking-RT1-v0", observation="tracking")
    observations = np.random.default_rng(0).uniform(-1, 1, (20, *env.observation_space.shape)).astype(np.float32)
    kwargs = {"policy_kwargs": {"net_arch": [32, 24]}, "seed": 0, "device": "cpu"}
    for model in (MPQDPG("MlpPolicy", env, n_actors=3, actor_averaging=1e-3, **kwargs), DDPG("MlpPolicy", env, **kwargs),
                  TD3("MlpPolicy", env, **kwargs)):  # fmt: skip
        expected, _ = model.predict(observations, deterministic=True)
        np.testing.assert_array_equal(_batch_predict(model)(list(range(20)), observations), expected)
