"""Scoring any controller's episodes by an agent's training reward."""

import math

import gymnasium as gym
import numpy as np
import pytest

import sb3_mpqdpg  # noqa: F401
from envs.controllers import make_controller
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.evaluate import save_env_kwargs
from sb3_mpqdpg.objective import main, scores, training_rewards
from sb3_mpqdpg.rollout import run_episode

TRAINING = {"observation": "tracking", "reward": "log", "cost_scale": 0.5, "precision_scale": 0.5,
            "precision_weight": 0.3}  # fmt: skip


def test_a_controllers_episode_is_scored_as_the_env_would_have_rewarded_it():
    env = gym.make("RemusTracking-RT1-v0", episode_steps=300, **TRAINING)
    controller = make_controller("los-pid", env)
    obs, _ = env.reset(seed=3)
    given, done = [], False
    while not done:
        action, _ = controller.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, _ = env.step(action)
        given.append(reward)
        done = terminated or truncated
    plain = gym.make("RemusTracking-RT1-v0", episode_steps=300)  # eq. (15)'s env: the same episode, other rewards
    record = run_episode(make_controller("los-pid", plain), plain, seed=3)
    np.testing.assert_allclose(training_rewards(record, env), given, rtol=1e-9, atol=1e-12)
    (row,) = scores([record], env, gamma=0.9)
    assert row["paper_total"] == pytest.approx(record.total_reward)
    assert row["training_sum"] == pytest.approx(sum(given))
    assert row["training_return"] == pytest.approx(sum(0.9**k * r for k, r in enumerate(given)))
    assert row["training_return"] > row["training_sum"]  # every reward is negative


def test_cli_scores_controllers_by_the_agents_reward_and_discount(tmp_path, capsys):
    model = MPQDPG("MlpPolicy", gym.make("RemusTracking-RT1-v0", **TRAINING), policy_kwargs={"net_arch": [16]},
                   gamma=0.9, seed=0)  # fmt: skip
    model.save(tmp_path / "agent.zip")
    save_env_kwargs(tmp_path / "agent.zip", TRAINING)
    table = main([f"A={tmp_path / 'agent.zip'}", "los-pid", "--episodes", "2", "--out", str(tmp_path / "out")])
    assert set(table) == {"A", "los-pid"}
    for rows in table.values():
        assert len(rows) == 2 and all(math.isfinite(v) for row in rows for v in row.values())
    # an untrained agent does not track: over the episode LOS-PID beats it on both starts, by eq. (15) and by its reward
    for k in ("paper_total", "training_sum"):
        assert all(pid[k] > own[k] for pid, own in zip(table["los-pid"], table["A"], strict=True))
    out = capsys.readouterr().out
    assert "gamma 0.9 of A: log (cost_scale 0.5, precision_scale 0.5 m, precision_weight 0.3)" in out
    assert "0/2, 0/2, 0/2" in out and "2/2, 2/2, " in out  # the agent never beats itself
    assert len((tmp_path / "out" / "objective.csv").read_text().splitlines()) == 1 + 4


def test_bad_arguments(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["los-pid", "nmpc"])
    assert "AGENT must be a saved model" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main([str(tmp_path / "missing.zip"), "los-pid"])
    assert "no saved model" in capsys.readouterr().err
    held = gym.make("RemusTracking-RT1-v0", episode_steps=20, action_repeat=2)
    record = run_episode(make_controller("los-pid", held), held, seed=0)
    with pytest.raises(ValueError, match="action_repeat"):
        training_rewards(record, held)
