"""The actor-saturation diagnosis of trained agents."""

import numpy as np
import pytest
import torch as th
from stable_baselines3 import DDPG

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.diagnostics import main, saturation_rows


def test_saturation_rows_by_hand():
    outputs = np.array([
        [[-1.0, -1.0], [-1.0, -1.0], [-1.0, -1.0], [-1.0, -1.0]],  # actor 0: stuck at -1
        [[1.0, 0.2], [-0.5, 0.995], [0.0, -0.4], [0.3, 0.0]],
    ])  # fmt: skip
    actor0, actor1, policy = saturation_rows(outputs)
    assert [r["who"] for r in (actor0, actor1, policy)] == ["actor 0", "actor 1", "policy (mean of actors)"]
    np.testing.assert_array_equal(actor0["saturated"], [1.0, 1.0])
    np.testing.assert_array_equal(actor1["saturated"], [0.25, 0.25])
    np.testing.assert_allclose(policy["mean"], [(-4 + 0.8) / 8, (-4 + 0.795) / 8])
    np.testing.assert_allclose(policy["high"], [0.0, -0.0025])  # no positive command is left
    np.testing.assert_allclose(policy["low"], [-0.75, -0.7])
    (single,) = saturation_rows(outputs[1:])
    assert single["who"] == "policy"


def test_cli_finds_the_stuck_actor_and_reads_sb3_ddpg(tmp_path, capsys):
    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", policy_kwargs={"net_arch": [16]}, seed=0)
    with th.no_grad():
        model.actor.members[1].layers[-1].bias.fill_(-50.0)  # actor 1 at -1 for every observation
    model.save(tmp_path / "mpq.zip")
    DDPG("MlpPolicy", "RemusTracking-RT1-v0", policy_kwargs={"net_arch": [16]}, seed=0).save(tmp_path / "ddpg.zip")
    results = main([f"MPQ={tmp_path / 'mpq.zip'}", f"ddpg:{tmp_path / 'ddpg.zip'}", "--samples", "200"])
    for actor0, actor1, policy in results["MPQ"].values():  # its own episode, random observations
        np.testing.assert_array_equal(actor1["saturated"], [1.0, 1.0])
        assert actor0["saturated"].max() == 0.0  # fresh: last layer at +-3e-3
        assert policy["high"].max() < -0.45  # the mean of a fresh actor and a stuck one
    (policy,) = results[f"ddpg:{tmp_path / 'ddpg.zip'}"]["200 random observations"]
    assert policy["who"] == "policy"
    out = capsys.readouterr().out
    assert "### MPQ" in out and "| own episode | actor 1 | 100 % | 100 % |" in out


def test_bad_arguments(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main([str(tmp_path / "missing.zip")])
    assert "no saved model" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main([str(tmp_path / "missing.zip"), "--samples", "0"])
    assert "--samples" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main([])
    assert "--snapshots RUN_FOLDER" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--snapshots", str(tmp_path)])
    assert "not an experiment run folder" in capsys.readouterr().err


def test_an_agent_is_diagnosed_on_the_env_options_it_was_trained_with(tmp_path):
    from pathlib import Path

    agent = Path(__file__).resolve().parents[1] / "trained_agents/mpqdpg/RemusTracking-RT1-v0_1/RemusTracking-RT1-v0.zip"
    (rows,) = [v for k, v in main([str(agent), "--env", "RemusTracking-RT1-v0", "--samples", "10"]).items()]
    own = rows["own episode"]
    assert [r["who"] for r in own] == ["actor 0", "actor 1", "policy (mean of actors)"]  # its 19-value observation fitted
