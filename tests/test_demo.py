"""The main job runs, writes its outputs, and resumes from its last checkpoint."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th
import yaml

from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.demo import DEFAULT_CONF, main
from sb3_mpqdpg.evaluate import saved_env_kwargs
from sb3_mpqdpg.rollout import run_episodes

PAPER_CONF = str(Path(__file__).resolve().parents[1] / "zoo_configs" / "mpqdpg.yml")
#: the env options of the demo's default config (zoo_configs/mpqdpg_tracking.yml)
TRACKING = yaml.safe_load(DEFAULT_CONF.read_text())["RemusTracking-RT1-v0"]["env_kwargs"]


def test_demo_trains_evaluates_and_resumes(tmp_path):
    summary = main(["--timesteps", "300", "--out", str(tmp_path), "--checkpoint-freq", "100"])
    assert set(summary) == {"total_reward", "rms_error", "max_error", "tracking_cost", "effort_cost",
                            "settled_rms_error", "lag", "offset"} and summary["total_reward"] < 0  # fmt: skip
    assert (tmp_path / "demo_RT1.png").stat().st_size > 10_000
    assert list((tmp_path / "tensorboard").rglob("events.out.tfevents.*"))
    assert sorted(p.name for p in (tmp_path / "checkpoints").glob("mpqdpg_*_steps.zip"))[-1] == "mpqdpg_300_steps.zip"
    main(["--timesteps", "450", "--out", str(tmp_path), "--checkpoint-freq", "100", "--resume"])
    model = MPQDPG.load(tmp_path / "mpqdpg_RT1.zip")
    assert model.num_timesteps == 450
    # against an uninterrupted 450-step run: the same policy at the checkpoint it resumed from, and the resumed
    # run's replay buffer starts with the uninterrupted run's first 300 transitions (it went on, not over)
    whole = tmp_path / "whole"
    main(["--timesteps", "450", "--out", str(whole), "--checkpoint-freq", "100"])
    at_300 = [MPQDPG.load(folder / "checkpoints" / "mpqdpg_300_steps.zip") for folder in (tmp_path, whole)]
    for a, b in zip(*(m.policy.parameters() for m in at_300), strict=True):
        assert th.equal(a, b)
    resumed, uninterrupted = (folder / "checkpoints" / "mpqdpg_replay_buffer_400_steps.pkl" for folder in (tmp_path, whole))
    model.load_replay_buffer(resumed)
    buffer = model.replay_buffer
    model.load_replay_buffer(uninterrupted)
    assert buffer.size() == model.replay_buffer.size() == 400  # a checkpoint of step k holds k transitions
    np.testing.assert_array_equal(buffer.observations[:300], model.replay_buffer.observations[:300])
    np.testing.assert_array_equal(buffer.actions[:300], model.replay_buffer.actions[:300])
    assert at_300[0].num_timesteps == 300 and at_300[0]._n_updates == 300 - at_300[0].learning_starts  # and its update
    # the default is the tracking formulation's config, and the model's env options are saved beside it
    assert model.observation_space.shape == (19,)
    assert saved_env_kwargs(tmp_path / "mpqdpg_RT1.zip") == TRACKING
    assert TRACKING["observation"] == "tracking" and TRACKING["reward"] == "log"


def test_demo_with_the_paper_config_trains_on_the_paper_formulation(tmp_path):
    main(["--timesteps", "200", "--out", str(tmp_path), "--conf", PAPER_CONF, "--n-actors", "3"])
    model = MPQDPG.load(tmp_path / "mpqdpg_RT1.zip")
    assert model.observation_space.shape == (10,) and model.n_actors == 3 and model.n_critics == 2
    assert yaml.safe_load((tmp_path / "mpqdpg_RT1" / "args.yml").read_text()) == {"env_kwargs": None}


def test_demo_keeps_the_best_policy_of_its_evaluations_and_returns_it(tmp_path):
    summary = main(["--timesteps", "300", "--out", str(tmp_path), "--select-every", "100", "--select-starts", "2"])
    best = yaml.safe_load((tmp_path / "mpqdpg_RT1_best.json").read_text())
    assert best["seeds"] == [100, 101] and best["timesteps"] in (100, 200, 300) and summary["selected_at"] == best["timesteps"]
    kept = MPQDPG.load(tmp_path / "mpqdpg_RT1_best.zip")
    assert kept.num_timesteps == best["timesteps"] and saved_env_kwargs(tmp_path / "mpqdpg_RT1_best.zip") == TRACKING
    # its mean over the two starts is the one recorded, and the final model's is no better
    env = gym.make("RemusTracking-RT1-v0", **TRACKING)

    def mean(model):
        return np.mean([record.total_reward for record in run_episodes(model, env, [(100, None), (101, None)])])

    assert mean(kept) == pytest.approx(best["mean_reward"], rel=1e-12)
    assert mean(MPQDPG.load(tmp_path / "mpqdpg_RT1.zip")) <= best["mean_reward"] or best["timesteps"] == 300
    assert summary["final_total_reward"] < 0 and summary["total_reward"] < 0
    assert (tmp_path / "demo_RT1.png").stat().st_size > 10_000
