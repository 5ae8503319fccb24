"""Bad input is refused with a message naming it: the launcher, the demo, the callbacks, export and specs."""

from pathlib import Path

import gymnasium as gym
import pytest

from envs import RemusTrackingEnv
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.callbacks import TrackingEvalCallback
from sb3_mpqdpg.demo import main as demo
from sb3_mpqdpg.experiments import load_spec
from sb3_mpqdpg.experiments.export import best_run, export_agent
from sb3_mpqdpg.zoo import config_env_kwargs, load_hyperparams, main as zoo

CONFIGS = Path(__file__).resolve().parents[1] / "zoo_configs"
BLOCK = "RemusTracking-RT1-v0:\n  policy: 'MlpPolicy'\n"


@pytest.mark.parametrize(
    ("block", "message"),
    [
        ("  noise_type: 'normal'\n", "noise_type needs noise_std"),
        ("  noise_type: 'pink'\n  noise_std: 0.1\n", "unknown noise_type 'pink'"),
        ("  normalize: true\n", r"\['normalize'\] are not supported outside rl_zoo3"),
    ],
)
def test_a_zoo_config_the_scripts_cannot_read_is_named(tmp_path, block, message):
    conf = tmp_path / "bad.yml"
    conf.write_text(BLOCK + block)
    with pytest.raises(ValueError, match=message):
        load_hyperparams(conf, "RemusTracking-RT1-v0", 2)
    with pytest.raises(ValueError, match="has no block for 'RemusTracking-RT2-v0'"):
        load_hyperparams(conf, "RemusTracking-RT2-v0", 2)


def test_env_kwargs_of_a_zoo_config_must_be_a_mapping(tmp_path):
    conf = tmp_path / "bad.yml"
    conf.write_text(BLOCK + "  env_kwargs: [1, 2]\n")
    with pytest.raises(ValueError, match="env_kwargs of 'RemusTracking-RT1-v0' must be a mapping"):
        config_env_kwargs(conf, "RemusTracking-RT1-v0")


def test_noise_dt_without_ou_noise_is_refused_by_the_zoo(tmp_path):
    conf = tmp_path / "normal_dt.yml"
    conf.write_text("Pendulum-v1:\n  n_timesteps: 50\n  policy: 'MlpPolicy'\n  noise_type: 'normal'\n"
                    "  noise_std: 0.1\n  noise_dt: 0.5\n  policy_kwargs: 'dict(net_arch=[8])'\n")  # fmt: skip
    with pytest.raises(ValueError, match="noise_dt needs noise_type: ornstein-uhlenbeck"):
        zoo(["train", "--algo", "mpqdpg", "--env", "Pendulum-v1", "--conf-file", str(conf),
             "--log-folder", str(tmp_path / "logs"), "--num-threads", "1"])  # fmt: skip


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--timesteps", "0"], "--timesteps must be >= 1"),
        (["--threads", "0"], "--threads must be >= 1"),
        (["--replay", "--exp-id", "0"], "--exp-id must be >= 1"),
        (["--conf", "no/such.yml"], "--conf: no zoo config no/such.yml"),
    ],
)
def test_the_demo_names_a_bad_argument(tmp_path, capsys, argv, message):
    with pytest.raises(SystemExit) as exited:
        demo([*argv, "--out", str(tmp_path)])
    assert exited.value.code == 2 and message in capsys.readouterr().err


def test_the_eval_callback_needs_an_env_id_where_the_training_env_has_none():
    with pytest.raises(ValueError, match="eval_freq must be >= 1"):
        TrackingEvalCallback(eval_freq=0)
    model = MPQDPG("MlpPolicy", RemusTrackingEnv("RT1", episode_steps=20), policy_kwargs={"net_arch": [4]}, device="cpu")
    with pytest.raises(ValueError, match="TrackingEvalCallback needs env_id"):
        model.learn(5, callback=TrackingEvalCallback(eval_freq=10))
    # with env_id it runs
    callback = TrackingEvalCallback(eval_freq=10, env_id="RemusTracking-RT1-v0", env_kwargs={"episode_steps": 20})
    model.learn(20, callback=callback)
    assert callback.last_record is not None and len(callback.last_record.rewards) == 20


def test_export_says_what_it_lacks(tmp_path):
    spec_file = tmp_path / "tiny.yml"
    spec_file.write_text("name: tiny\nepisodes: 2\nseeds: [0]\ntrajectories: [RT1]\nvariants:\n"
                         "  a: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml}\n")  # fmt: skip
    spec = load_spec(spec_file)
    with pytest.raises(ValueError, match="variant 'b' is not in spec 'tiny'"):
        best_run(spec, tmp_path / "out", "b", "RT1")
    with pytest.raises(ValueError, match="does not run 'a' on trajectory 'RT2'"):
        best_run(spec, tmp_path / "out", "a", "RT2")
    with pytest.raises(ValueError, match="has been evaluated yet"):
        best_run(spec, tmp_path / "out", "a", "RT1")
    with pytest.raises(ValueError, match="has finished yet"):
        best_run(spec, tmp_path / "out", "a", "RT1", model="final")
    with pytest.raises(ValueError, match=r"model must be one of \['best', 'final'\], got 'last'"):
        best_run(spec, tmp_path / "out", "a", "RT1", model="last")
    with pytest.raises(ValueError, match=r"seed must be one of the seeds 'a' runs on RT1 \(\[0\]\), got True"):
        best_run(spec, tmp_path / "out", "a", "RT1", seed=True)
    with pytest.raises(ValueError, match="exp_id must be an integer >= 1"):
        export_agent(spec, tmp_path / "out", "a", "RT1", tmp_path / "agents", exp_id=0)


def test_a_spec_file_that_is_not_a_spec(tmp_path):
    with pytest.raises(ValueError, match="no spec file"):
        load_spec(tmp_path / "missing.yml")
    listed = tmp_path / "list.yml"
    listed.write_text("- name: a\n- name: b\n")
    with pytest.raises(ValueError, match="not a mapping of keys"):
        load_spec(listed)
    partial = tmp_path / "partial.yml"
    partial.write_text("name: p\nepisodes: 2\n")
    with pytest.raises(ValueError, match=r"missing \['seeds', 'trajectories', 'variants'\]"):
        load_spec(partial)
    assert gym.make("RemusTracking-RT1-v0") is not None  # the registry is intact after the failures


def test_one_table_of_algorithms_for_every_script():
    from stable_baselines3 import TD3

    from sb3_mpqdpg.algorithms import ALGORITHM_NAMES, algorithm_class
    from sb3_mpqdpg.evaluate import ALGOS
    from sb3_mpqdpg.experiments.spec import ALGOS as SPEC_ALGOS

    assert ALGOS == SPEC_ALGOS == ALGORITHM_NAMES and algorithm_class("td3") is TD3
    with pytest.raises(ValueError, match="unknown algorithm 'sac'"):
        algorithm_class("sac")
