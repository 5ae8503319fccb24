"""Exporting the best agent of a variant in rl_zoo3's layout, and policy-only saves."""

import numpy as np
import pytest
import yaml

from sb3_mpqdpg.experiments import load_spec, run_spec

from experiment_helpers import read_rows, write_spec


def test_the_best_agent_exports_loads_and_replays(tmp_path, capsys):
    from sb3_mpqdpg import MPQDPG
    from sb3_mpqdpg import demo, evaluate
    from sb3_mpqdpg.experiments import export_agent
    from sb3_mpqdpg.experiments.__main__ import main as experiments_main
    from sb3_mpqdpg.experiments.export import find_agents
    from sb3_mpqdpg.zoo import main as zoo

    spec_file = write_spec(tmp_path, name="agents", episodes=4, seeds="[0, 1]")
    spec = load_spec(spec_file)
    out = tmp_path / "out"
    run_spec(spec, out, executor="serial")
    bests = {}
    for cfg in spec.runs():
        if cfg.variant == "mpqdpg-n2":
            with np.load(cfg.folder(out) / "best_eval.npz") as data:
                bests[cfg.seed] = float(data["eval_reward"])
    agents = tmp_path / "trained_agents"
    path = export_agent(spec, out, "mpqdpg-n2", "RT1", agents)
    assert path == agents / "mpqdpg" / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip"
    assert find_agents(agents) == find_agents(agents, "RemusTracking-RT1-v0") == [path]
    assert find_agents(agents, "RemusTracking-RT2-v0") == []
    source = yaml.safe_load((path.parent / "source.yml").read_text())
    assert source["eval_reward"] == max(bests.values()) and source["seed"] == max(bests, key=bests.get)
    replay = demo.main(["--replay", "--agents", str(agents), "--out", str(tmp_path / "replay")])
    assert source["fixed_start_replay"]["total_reward"] == pytest.approx(replay["total_reward"], abs=1e-3)
    assert "mpqdpg/RemusTracking-RT1-v0_1/RemusTracking-RT1-v0.zip" in (agents / "README.md").read_text()
    # the exported agent acts as the best evaluated model did, and is smaller (no optimizer moments)
    best_path = out / "RT1" / "mpqdpg-n2" / f"seed_{source['seed']}" / "best_model.zip"
    best = MPQDPG.load(best_path, device="cpu")
    agent = MPQDPG.load(path, device="cpu")
    obs = np.random.default_rng(0).uniform(-1, 1, size=(16, agent.observation_space.shape[0])).astype(np.float32)
    np.testing.assert_array_equal(agent.predict(obs, deterministic=True)[0], best.predict(obs, deterministic=True)[0])
    assert path.stat().st_size < best_path.stat().st_size
    # replayable with the evaluation CLI, the zoo's enjoy (env_kwargs from args.yml) and the demo
    evaluate.main([f"mpq-agent={path}", "--env", "RemusTracking-RT1-v0", "--episodes", "1", "--out", str(tmp_path / "eval")])
    assert "mpq-agent" in capsys.readouterr().out
    zoo(["enjoy", "--algo", "mpqdpg", "--env", "RemusTracking-RT1-v0", "-f", str(agents), "--exp-id", "1",
         "--no-render", "-n", "60"])  # fmt: skip
    summary = demo.main(["--replay", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert (tmp_path / "demo" / "replay_RT1.png").exists() and np.isfinite(summary["total_reward"])
    assert "replaying" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="no published mpqdpg agent"):
        demo.main(["--replay", "--trajectory", "RT2", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    with pytest.raises(ValueError, match="not in spec"):
        export_agent(spec, out, "td3", "RT1", agents)
    # an agent kept beside the published one: its own experiment id, in the index, not replayed by the demo
    kept = export_agent(spec, out, "mpqdpg-n2", "RT1", agents, exp_id=2)
    assert kept == agents / "mpqdpg" / "RemusTracking-RT1-v0_2" / "RemusTracking-RT1-v0.zip"
    assert find_agents(agents, "RemusTracking-RT1-v0") == [path]
    assert find_agents(agents, exp_id=None) == [path, kept]
    assert "RemusTracking-RT1-v0_2/RemusTracking-RT1-v0.zip" in (agents / "README.md").read_text()
    with pytest.raises(ValueError, match="exp_id"):
        export_agent(spec, out, "mpqdpg-n2", "RT1", agents, exp_id=0)
    # the model training ended with (a fixed budget's policy): of the seed whose last evaluation is best, or the seed named
    lasts = {cfg.seed: float(read_rows(cfg.folder(out) / "eval.csv")[-1]["eval_reward"])
             for cfg in spec.runs() if cfg.variant == "mpqdpg-n2"}  # fmt: skip
    assert all(int(read_rows(cfg.folder(out) / "eval.csv")[-1]["episode"]) == 4 for cfg in spec.runs())
    final = export_agent(spec, out, "mpqdpg-n2", "RT1", agents, exp_id=3, model="final")
    source = yaml.safe_load((final.parent / "source.yml").read_text())
    assert (source["model"], source["episode"], source["seed"]) == ("final", 4, max(lasts, key=lasts.get))
    assert source["eval_reward"] == lasts[source["seed"]]
    ended = MPQDPG.load(out / "RT1" / "mpqdpg-n2" / f"seed_{source['seed']}" / "model.zip", device="cpu")
    np.testing.assert_array_equal(MPQDPG.load(final, device="cpu").predict(obs, deterministic=True)[0],
                                  ended.predict(obs, deterministic=True)[0])  # fmt: skip
    assert "| 4 (final) |" in (agents / "README.md").read_text()
    other = 1 - source["seed"]
    experiments_main(["export", str(spec_file), "--out", str(out), "--variant", "mpqdpg-n2", "--trajectory", "RT1",
                      "--to", str(agents), "--exp-id", "3", "--model", "final", "--seed", str(other)])  # fmt: skip
    assert yaml.safe_load((final.parent / "source.yml").read_text())["seed"] == other
    with pytest.raises(ValueError, match=r"seed must be one of the seeds 'mpqdpg-n2' runs on RT1 \(\[0, 1\]\), got 5"):
        export_agent(spec, out, "mpqdpg-n2", "RT1", agents, exp_id=3, seed=5)
    with pytest.raises(ValueError, match=r"model must be one of \['best', 'final'\], got 'last'"):
        export_agent(spec, out, "mpqdpg-n2", "RT1", agents, exp_id=3, model="last")
    # the baseline's agent beside it: the demo still replays MPQ-DPG's unless asked for the baseline's
    baseline = export_agent(spec, out, "ddpg", "RT1", agents)
    assert baseline == agents / "ddpg_paper" / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip"
    assert find_agents(agents, "RemusTracking-RT1-v0") == [baseline, path]
    assert find_agents(agents, "RemusTracking-RT1-v0", algo="mpqdpg") == [path]
    capsys.readouterr()
    demo.main(["--replay", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert f"replaying {path} (published agent)" in capsys.readouterr().out
    demo.main(["--replay", "--algo", "ddpg_paper", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert f"replaying {baseline}" in capsys.readouterr().out
    demo.main(["--replay", "--exp-id", "2", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert f"replaying {kept} (agent kept beside the published one, experiment id 2)" in capsys.readouterr().out  # on request
    with pytest.raises(SystemExit, match=r"no kept ddpg_paper agent .* experiment id 2"):
        demo.main(
            ["--replay", "--algo", "ddpg_paper", "--exp-id", "2", "--agents", str(agents), "--out", str(tmp_path / "demo")]
        )


def test_policy_only_save_is_smaller_replays_the_same_and_leaves_the_model_as_it_was(tmp_path):
    import torch as th

    from sb3_mpqdpg import MPQDPG
    from sb3_mpqdpg.common.saving import save_policy_only

    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", policy_kwargs={"net_arch": [32, 32]}, learning_starts=20, seed=0)
    model.learn(40)
    moments = [{k: v.clone() for k, v in s.items()} for opt in model.policy.actor_optimizers for s in opt.state.values()]
    save_policy_only(model, tmp_path / "policy.zip")
    model.save(tmp_path / "full.zip")
    assert (tmp_path / "policy.zip").stat().st_size < 0.6 * (tmp_path / "full.zip").stat().st_size
    after = [s for opt in model.policy.actor_optimizers for s in opt.state.values()]
    assert len(after) == len(moments) and all(th.equal(a[k], b[k]) for a, b in zip(after, moments, strict=True) for k in b)
    obs = np.random.default_rng(0).uniform(-5, 5, size=(16, model.observation_space.shape[0])).astype(np.float32)
    loaded = MPQDPG.load(tmp_path / "policy.zip", device="cpu")
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])


def test_an_agent_saved_without_its_target_networks_acts_the_same_and_the_model_keeps_them(tmp_path):
    import torch as th

    from sb3_mpqdpg import MPQDPG
    from sb3_mpqdpg.common.saving import save_policy_only

    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", policy_kwargs={"net_arch": [32, 32]}, learning_starts=20,
                   target_tau=0.1, actor_averaging=0.1, seed=0)  # fmt: skip
    model.learn(40)
    targets = {k: v.clone() for k, v in model.policy.state_dict().items() if "_target." in k}
    assert targets
    save_policy_only(model, tmp_path / "with.zip")
    save_policy_only(model, tmp_path / "acting.zip", targets=False)
    assert (tmp_path / "acting.zip").stat().st_size < 0.75 * (tmp_path / "with.zip").stat().st_size
    # the model keeps its targets and its configuration, and trains on with them
    assert model.target_tau == 0.1 and model.policy_kwargs["target_tau"] == 0.1 and model.policy.target_tau == 0.1
    state = model.policy.state_dict()
    assert all(th.equal(state[k], v) for k, v in targets.items())
    loaded = MPQDPG.load(tmp_path / "acting.zip", device="cpu")
    assert loaded.target_tau is None and loaded.policy.actor_target is None
    assert not any("_target." in k for k in loaded.policy.state_dict())
    obs = np.random.default_rng(0).uniform(-5, 5, size=(16, model.observation_space.shape[0])).astype(np.float32)
    for deterministic in (True, False):  # the weight average and the live actors' mean (no noise in predict)
        np.testing.assert_array_equal(loaded.predict(obs, deterministic=deterministic)[0],
                                      model.predict(obs, deterministic=deterministic)[0])  # fmt: skip
    model.learn(10, reset_num_timesteps=False)  # the targets still follow
    assert not all(th.equal(model.policy.state_dict()[k], v) for k, v in targets.items())
