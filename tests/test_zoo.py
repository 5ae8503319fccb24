"""rl_zoo3 runs through the sb3_mpqdpg.zoo launcher, and the tracking callbacks."""

import inspect
from pathlib import Path

import gymnasium as gym
import numpy as np
import optuna
import pytest
import yaml
from stable_baselines3 import DDPG
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.callbacks import TrackingEvalCallback, TrackingMetricsCallback, episode_metrics
from sb3_mpqdpg.common.symmetry import MirroredReplayBuffer
from sb3_mpqdpg.zoo import main

CONFIGS = Path(__file__).resolve().parents[1] / "zoo_configs"
TINY = ["-params", "policy_kwargs:dict(net_arch=[8, 8])", "learning_starts:100",
        "callback:['sb3_mpqdpg.callbacks.TrackingMetricsCallback', "
        "{'sb3_mpqdpg.callbacks.TrackingEvalCallback': {'eval_freq': 600}}]"]  # fmt: skip


def events(folder: Path) -> EventAccumulator:
    (run,) = [p.parent for p in folder.rglob("events.out.tfevents.*")]
    acc = EventAccumulator(str(run))
    acc.Reload()
    return acc


@pytest.fixture(scope="module")
def zoo_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("zoo")
    main(["train", "--algo", "mpqdpg", "--env", "RemusTracking-RT1-v0", "--conf-file", str(CONFIGS / "mpqdpg.yml"),
          "-n", "1100", "--tensorboard-log", str(tmp / "runs"), "--log-folder", str(tmp / "logs"), "--seed", "0",
          "--eval-freq", "-1", "--log-interval", "1", "--num-threads", "1", *TINY])  # fmt: skip
    return tmp


def test_zoo_train_writes_the_model_and_the_callbacks_tags(zoo_run):
    model_path = zoo_run / "logs" / "mpqdpg" / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip"
    model = MPQDPG.load(model_path)
    assert model.n_actors == 2 and model.n_critics == 2 and model.batch_size == 64
    assert model.action_noise._dt == 1.0 and np.all(model.action_noise._sigma == 0.32)  # noise_dt applied
    acc = events(zoo_run / "runs")
    scalars = set(acc.Tags()["scalars"])
    for tag in ["tracking/episode_reward", "tracking/rms_error", "tracking/max_error", "tracking/mean_abs_thrust",
                "tracking/mean_abs_rudder", "tracking/thrust_saturation_fraction", "tracking/rudder_saturation_fraction",
                "eval_tracking/rms_error", "eval_tracking/episode_reward", "train/critic_loss", "train/eabe_max",
                "train/critic_0_selected", "rollout/ep_rew_mean"]:  # fmt: skip
        assert tag in scalars, tag
    assert "eval_tracking/trajectory" in acc.Tags()["images"]
    (episode,) = acc.Scalars("tracking/episode_reward")
    assert episode.step == 1000 and episode.value < 0
    monitor = (zoo_run / "logs" / "mpqdpg" / "RemusTracking-RT1-v0_1" / "0.monitor.csv").read_text().splitlines()
    assert float(monitor[2].split(",")[0]) == pytest.approx(episode.value, rel=1e-5)  # the same episode total


def test_zoo_enjoy_replays_the_model_deterministically(zoo_run, capsys):
    from sb3_mpqdpg.rollout import run_episode

    main(["enjoy", "--algo", "mpqdpg", "--env", "RemusTracking-RT1-v0", "-f", str(zoo_run / "logs"), "--exp-id", "1",
          "-n", "50", "--no-render", "--deterministic", "--num-threads", "1", "--seed", "3",
          "--env-kwargs", "episode_steps:50"])  # fmt: skip
    printed = [line for line in capsys.readouterr().out.splitlines() if line.startswith("Episode Reward:")]
    assert len(printed) == 1  # one 50-step episode
    model = MPQDPG.load(zoo_run / "logs" / "mpqdpg" / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip")
    expected = run_episode(model, gym.make("RemusTracking-RT1-v0", episode_steps=50), seed=3).total_reward
    assert float(printed[0].split(":")[1]) == pytest.approx(expected, abs=0.006)  # enjoy prints 2 decimals


def test_zoo_optimize_two_tiny_trials(tmp_path):
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    main(["optimize", "--algo", "mpqdpg", "--env", "Pendulum-v1", "--conf-file", str(CONFIGS / "mpqdpg.yml"),
          "-n", "150", "--n-trials", "2", "--n-jobs", "1", "--sampler", "random", "--pruner", "none",
          "--n-evaluations", "1", "--eval-episodes", "1", "--storage", storage, "--study-name", "tiny",
          "--log-folder", str(tmp_path / "logs"), "--seed", "0", "--num-threads", "1",
          "-params", "learning_starts:50", "buffer_size:1000"])  # fmt: skip
    study = optuna.load_study(study_name="tiny", storage=storage)
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert len(done) == 2
    assert {"n_actors", "n_critics", "critic_selection", "actor_learning_rate"} <= set(done[0].params)


def test_zoo_errors(tmp_path, capsys):
    with pytest.raises(SystemExit) as exited:
        main(["train", "--algo", "nope", "--env", "Pendulum-v1"])
    assert exited.value.code == 2 and "invalid choice: 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exited:
        main(["fly"])
    assert exited.value.code == 2 and "usage: python -m sb3_mpqdpg.zoo {train,enjoy,optimize}" in capsys.readouterr().err
    conf = tmp_path / "only_pendulum.yml"
    conf.write_text("Pendulum-v1:\n  n_timesteps: 100\n  policy: 'MlpPolicy'\n")
    with pytest.raises(ValueError, match="Hyperparameters not found"):
        main(["train", "--algo", "mpqdpg", "--env", "RemusTracking-RT2-v0", "--conf-file", str(conf),
              "--log-folder", str(tmp_path / "logs")])  # fmt: skip


# ---------------------------------------------------------------- one source of truth
def block(name, env_id="RemusTracking-RT1-v0"):
    return yaml.safe_load((CONFIGS / name).read_text())[env_id]


def test_mpqdpg_yaml_is_the_class_defaults():
    conf = block("mpqdpg.yml")
    defaults = {k: p.default for k, p in inspect.signature(MPQDPG).parameters.items()}
    for key, value in conf.items():
        if key in ("n_timesteps", "policy", "noise_type", "noise_std", "noise_dt", "policy_kwargs", "callback"):
            continue
        assert value == defaults[key], key
    assert conf["n_timesteps"] == 1_500_000
    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", device="cpu")
    noise = model.action_noise
    assert (conf["noise_std"], conf["noise_dt"]) == (noise._sigma[0], noise._dt)
    assert model.policy.net_arch == eval(conf["policy_kwargs"])["net_arch"]
    assert block("mpqdpg.yml", "RemusTracking-RT2-v0") == conf


@pytest.mark.parametrize("name", ["ddpg_paper.yml", "ddpg.yml", "td3.yml"])
def test_baselines_share_networks_noise_buffer_and_batch(name):
    mpq, other = block("mpqdpg.yml"), block(name)
    for key in ("policy_kwargs", "noise_type", "noise_std", "noise_dt", "buffer_size", "batch_size", "gamma",
                "learning_starts", "train_freq", "gradient_steps", "n_timesteps"):  # fmt: skip
        assert other[key] == mpq[key], key
    if name == "ddpg_paper.yml":
        for key in ("learning_rate", "actor_learning_rate", "critic_weight_decay"):
            assert other[key] == mpq[key], key


# ---------------------------------------------------------------- the callbacks in plain SB3
def test_episode_metrics():
    errors = np.array([[3.0, 4.0], [0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    taus = np.array([[86.0, 0.1], [-86.0, 0.0], [10.0, -0.2], [0.0, 0.2]])
    m = episode_metrics(errors, taus, np.array([-86.0, -0.2]), np.array([86.0, 0.2]))
    assert m["rms_error"] == pytest.approx(np.sqrt((25 + 0 + 1 + 1) / 4))
    assert m["max_error"] == 5.0
    assert m["mean_abs_thrust"] == pytest.approx(45.5) and m["mean_abs_rudder"] == pytest.approx(0.125)
    assert m["thrust_saturation_fraction"] == 0.5 and m["rudder_saturation_fraction"] == 0.5


def test_callbacks_with_plain_sb3_ddpg(tmp_path):
    env_kwargs = {"episode_steps": 40}
    env = gym.make("RemusTracking-RT2-v0", **env_kwargs)
    model = DDPG("MlpPolicy", env, learning_starts=20, policy_kwargs={"net_arch": [8]}, tensorboard_log=str(tmp_path), seed=0)
    evaluation = TrackingEvalCallback(eval_freq=60, env_id="RemusTracking-RT2-v0", env_kwargs=env_kwargs)
    model.learn(120, callback=[TrackingMetricsCallback(), evaluation])
    acc = events(tmp_path)
    assert [e.step for e in acc.Scalars("tracking/rms_error")] == [40, 80, 120]
    assert [e.step for e in acc.Scalars("eval_tracking/rms_error")] == [60, 120]
    assert acc.Scalars("eval_tracking/rms_error")[-1].value == pytest.approx(evaluation.last_record.rms_error, rel=1e-5)
    assert "eval_tracking/trajectory" in acc.Tags()["images"]
    with pytest.raises(ValueError, match="eval_freq"):
        TrackingEvalCallback(eval_freq=0)


# ---------------------------------------------------------------- the tracking formulation's config


#: experiments/tracking.yml's chosen variants, which zoo_configs/mpqdpg_tracking.yml holds for RT1, RT2 and the
#: random references
CHOSEN = {
    "RemusTracking-RT1-v0": "mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3",
    "RemusTracking-RT2-v0": "mpqdpg-n2-avg5e-5-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror-utd2",
    "RemusTracking-Random-v0": "mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-general-radius6.5-curvature-mirror",
}


@pytest.mark.parametrize("env_id", sorted(CHOSEN))
def test_tracking_config_is_the_chosen_screening_run(env_id):
    """One source of truth: the zoo config trains what the screening study's chosen variant ran."""
    from sb3_mpqdpg.experiments.spec import load_spec

    spec = load_spec(CONFIGS.parent / "experiments" / "tracking.yml")
    (run,) = [r for r in spec.runs() if r.variant == CHOSEN[env_id] and r.env_id == env_id and r.seed == 0]
    assert Path(run.conf).name == "mpqdpg.yml"
    expected = {**block("mpqdpg.yml", env_id), **run.hyperparams}
    expected.update(env_kwargs=run.env_kwargs, n_timesteps=run.episodes * 1000)
    assert block("mpqdpg_tracking.yml", env_id) == expected


def test_the_general_tracking_config_is_the_paper_config_on_the_tracking_env():
    tracking, paper = block("mpqdpg_tracking.yml", "RemusTracking-v0"), block("mpqdpg.yml", "RemusTracking-v0")
    assert tracking.pop("env_kwargs") == {"observation": "tracking", "reward": "log"}
    assert tracking.pop("n_timesteps") == 150_000  # the goal's 150 episodes
    assert tracking.pop("actor_averaging") == 1e-4  # ours: experiments/tracking.yml's avg1e-4, the generalist's
    paper.pop("n_timesteps")
    assert tracking == paper


def test_zoo_train_and_enjoy_use_the_configs_env_kwargs(tmp_path):
    from sb3_mpqdpg.zoo import with_config_env_kwargs

    conf = str(CONFIGS / "mpqdpg_tracking.yml")
    flags = ["--algo", "mpqdpg", "--env", "RemusTracking-RT2-v0", "--conf-file", conf]
    options = ["observation:'tracking'", "reward:'log'", "precision_scale:0.5"]
    assert with_config_env_kwargs(flags)[-4:] == ["--env-kwargs", *options]
    mine = [*flags, "--env-kwargs", "reward:'paper'"]
    assert with_config_env_kwargs(mine) == mine  # the command line's own --env-kwargs win
    main(["train", *flags, "-n", "1100", "--log-folder", str(tmp_path / "logs"), "--seed", "0", "--eval-freq", "-1",
          "--num-threads", "1", *TINY])  # fmt: skip
    run = tmp_path / "logs" / "mpqdpg" / "RemusTracking-RT2-v0_1"
    model = MPQDPG.load(run / "RemusTracking-RT2-v0.zip")
    assert model.observation_space.shape == (19,)
    saved = yaml.load(
        (run / "RemusTracking-RT2-v0" / "args.yml").read_text(), Loader=yaml.UnsafeLoader
    )  # as rl_zoo3 writes it
    assert saved["env_kwargs"] == {"observation": "tracking", "reward": "log", "precision_scale": 0.5}
    assert isinstance(model.replay_buffer, MirroredReplayBuffer)  # RT2's mirror_probability
    # enjoy builds the env from args.yml: a 10-value observation would not fit the policy
    main(["enjoy", "--algo", "mpqdpg", "--env", "RemusTracking-RT2-v0", "-f", str(tmp_path / "logs"), "--exp-id", "1",
          "-n", "20", "--no-render", "--deterministic", "--num-threads", "1"])  # fmt: skip


@pytest.mark.parametrize(
    ("argv", "code", "message"),
    [
        (["sb3_mpqdpg.zoo", "train", "--algo", "nope", "--env", "Pendulum-v1"], 2, "invalid choice: 'nope'"),
        (["sb3_mpqdpg.evaluate", "--help"], 0, "usage:"),
        (["sb3_mpqdpg.demo", "--help"], 0, "usage:"),
        (["sb3_mpqdpg.diagnostics", "--help"], 0, "usage:"),
        (["sb3_mpqdpg.experiments", "--help"], 0, "usage:"),
    ],
)
def test_every_command_line_runs_as_a_module(argv, code, message):
    """``python -m ...`` as a user types it: the module's ``__main__`` block comes after everything ``main`` uses."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", *argv], capture_output=True, text=True, cwd=CONFIGS.parent, timeout=120)
    assert done.returncode == code, done.stderr[-2000:]
    assert message in done.stdout + done.stderr
