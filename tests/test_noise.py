"""Annealed exploration noise (ours): its schedule, its configuration, and that it survives a save and a resume."""

import numpy as np
import pytest
from stable_baselines3.common.noise import ActionNoise, NormalActionNoise, OrnsteinUhlenbeckActionNoise

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.common.noise import AnnealedActionNoise
from sb3_mpqdpg.zoo import _with_noise_dt, load_hyperparams

from tests.test_zoo import CONFIGS


class Ones(ActionNoise):
    def __init__(self):
        self.resets = 0

    def __call__(self):
        return np.ones(2)

    def reset(self):
        self.resets += 1


def test_full_scale_then_linearly_down_then_the_final_scale():
    noise = AnnealedActionNoise(Ones(), start=4, end=8, final_scale=0.2)
    factors = [noise()[0] for _ in range(12)]
    np.testing.assert_allclose(factors, [1, 1, 1, 1, 1, 0.8, 0.6, 0.4, 0.2, 0.2, 0.2, 0.2], rtol=1e-12)
    noise.reset()  # an episode's end resets the process, not the schedule
    assert noise.base.resets == 1 and noise()[0] == pytest.approx(0.2)
    # an OU process keeps its own dynamics: the annealed samples are its own, scaled
    base = OrnsteinUhlenbeckActionNoise(np.zeros(2), 0.32 * np.ones(2), theta=0.15, dt=1.0)
    twin = OrnsteinUhlenbeckActionNoise(np.zeros(2), 0.32 * np.ones(2), theta=0.15, dt=1.0)
    np.random.seed(0)
    half = AnnealedActionNoise(base, 0, 0, 0.5)
    scaled = [half() for _ in range(5)]
    np.random.seed(0)
    np.testing.assert_allclose(scaled, [0.5 * twin() for _ in range(5)], rtol=1e-12)


def test_noise_anneal_in_a_config_wraps_its_noise():
    params = load_hyperparams(CONFIGS / "mpqdpg.yml", "RemusTracking-RT1-v0", 2,
                              {"noise_anneal": {"start": 5e4, "end": 100000, "final_scale": 0.25}})  # fmt: skip
    noise = params["action_noise"]
    assert isinstance(noise, AnnealedActionNoise) and (noise.start, noise.end, noise.final_scale) == (50000, 100000, 0.25)
    assert isinstance(noise.base, OrnsteinUhlenbeckActionNoise) and noise.base._dt == 1.0 and noise.base._sigma[0] == 0.32
    # rl_zoo3's route: after its own noise is built (and noise_dt applied)
    built = _with_noise_dt(lambda self, h, s, e: {**h, "action_noise": NormalActionNoise(np.zeros(2), np.ones(2))})
    params = built(None, {"noise_anneal": {"start": 0, "end": 10, "final_scale": 0.0}}, {}, None)
    assert "noise_anneal" not in params and isinstance(params["action_noise"].base, NormalActionNoise)


@pytest.mark.parametrize(
    ("anneal", "named"),
    [
        ({"start": 10, "end": 5, "final_scale": 0.1}, "end must be >= its start"),
        ({"start": -1, "end": 5, "final_scale": 0.1}, "start must be a whole number"),
        ({"start": 0, "end": 2.5, "final_scale": 0.1}, "end must be a whole number"),
        ({"start": 0, "end": float("inf"), "final_scale": 0.1}, "end must be a whole number"),
        ({"start": True, "end": 5, "final_scale": 0.1}, "start must be a whole number"),
        ({"start": 0, "end": 5, "final_scale": True}, "final_scale must be a number in"),
        ({"start": 0, "end": 5, "final_scale": 1.5}, "final_scale must be a number in"),
        ({"start": 0, "end": 5}, "the keys"),
        ([0, 5, 0.1], "the keys"),
    ],
)
def test_bad_noise_anneal_names_itself(anneal, named):
    with pytest.raises(ValueError, match=named):
        load_hyperparams(CONFIGS / "mpqdpg.yml", "RemusTracking-RT1-v0", 2, {"noise_anneal": anneal})
    with pytest.raises(ValueError, match="noise_anneal needs an exploration noise"):
        load_hyperparams(CONFIGS / "mpqdpg.yml", "Pendulum-v1", 1, {"noise_type": None, "noise_anneal": anneal})


def test_one_sample_per_step_and_the_count_is_saved(tmp_path):
    noise = AnnealedActionNoise(OrnsteinUhlenbeckActionNoise(np.zeros(2), 0.32 * np.ones(2), dt=1.0), 100, 200, 0.1)
    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", action_noise=noise, learning_starts=64,
                   policy_kwargs={"net_arch": [8, 8]}, seed=0, device="cpu")  # fmt: skip
    model.learn(300)
    assert model.action_noise is noise and noise.samples == 300
    model.save(tmp_path / "m")
    loaded = MPQDPG.load(tmp_path / "m", device="cpu")
    assert loaded.action_noise.samples == noise.samples and loaded.action_noise.scale() == pytest.approx(0.1)


@pytest.mark.parametrize("noise_type", ["ornstein-uhlenbeck", "normal"])
def test_noise_std_may_give_each_action_its_own_scale(noise_type):
    params = load_hyperparams(CONFIGS / "mpqdpg.yml", "RemusTracking-RT1-v0", 2,
                              {"noise_type": noise_type, "noise_std": [0.08, 0.32]})  # fmt: skip
    noise = params["action_noise"]
    samples = np.array([noise() for _ in range(20000)])
    stationary = 1.0 / np.sqrt(2 * 0.15) if noise_type == "ornstein-uhlenbeck" else 1.0  # OU, theta 0.15, dt 1
    np.testing.assert_allclose(samples.std(axis=0), np.array([0.08, 0.32]) * stationary, rtol=0.1)
    # rl_zoo3's route checks the list before it broadcasts it
    built = _with_noise_dt(lambda self, h, s, e: h)
    env = type("Env", (), {"action_space": type("Box", (), {"shape": (2,)})()})()
    with pytest.raises(ValueError, match="noise_std must be a number >= 0 or a list of 2"):
        built(None, {"noise_std": [0.1, 0.2, 0.3]}, {}, env)


@pytest.mark.parametrize("noise_std", [[0.1, 0.2, 0.3], [0.1, -0.2], -0.1, "0.3", [[0.1, 0.2]], [0.1, float("nan")]])
def test_bad_noise_std_names_itself(noise_std):
    with pytest.raises(ValueError, match="noise_std must be a number >= 0 or a list of 2"):
        load_hyperparams(CONFIGS / "mpqdpg.yml", "RemusTracking-RT1-v0", 2, {"noise_std": noise_std})
