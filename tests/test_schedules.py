"""Learning rates written ``lin_X`` in a config (rl_zoo3's format): both of MPQ-DPG's rates fall linearly to 0."""

import itertools

import pytest
from stable_baselines3.common.callbacks import BaseCallback

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.zoo import _with_noise_dt, learning_rate_schedules, load_hyperparams

from tests.test_zoo import CONFIGS


class Rates(BaseCallback):
    """The actors' and the critics' optimizer learning rates after every step."""

    def __init__(self):
        super().__init__()
        self.actor, self.critic = [], []

    def _on_step(self) -> bool:
        self.actor.append({g["lr"] for o in self.model.policy.actor_optimizers for g in o.param_groups})
        self.critic.append({g["lr"] for o in self.model.policy.critic_optimizers for g in o.param_groups})
        return True


def test_lin_rates_fall_linearly_from_their_start_to_zero_over_the_run():
    params = load_hyperparams(CONFIGS / "mpqdpg.yml", "Pendulum-v1", 1,
                              {"learning_rate": "lin_1e-3", "actor_learning_rate": "lin_4e-4"})  # fmt: skip
    params.update(learning_starts=10, buffer_size=1000, policy_kwargs={"net_arch": [16]})
    model = MPQDPG("MlpPolicy", "Pendulum-v1", seed=0, **params)
    rates = Rates()
    total = 200
    model.learn(total, callback=rates)
    # one rate for every actor and one for every critic at each step, set by the step's training
    assert all(len(a) == 1 and len(c) == 1 for a, c in zip(rates.actor, rates.critic, strict=True))
    actor = [a.pop() for a in rates.actor]
    critic = [c.pop() for c in rates.critic]
    for step in (20, 100, 199):  # the training before step k + 1's callback ran at progress 1 - k / total
        progress = 1 - step / total
        assert actor[step] == pytest.approx(4e-4 * progress, rel=1e-6)
        assert critic[step] == pytest.approx(1e-3 * progress, rel=1e-6)
    assert all(later <= earlier for earlier, later in itertools.pairwise(actor))


def test_rl_zoo3_route_converts_the_actor_rate_too():
    built = _with_noise_dt(lambda self, h, s, e: h)  # rl_zoo3's own preprocessing, as a no-op
    params = built(None, {"actor_learning_rate": "lin_1e-3", "learning_rate": 1e-3}, {}, None)
    assert params["actor_learning_rate"](0.25) == pytest.approx(2.5e-4)
    assert params["learning_rate"] == 1e-3


@pytest.mark.parametrize("value", ["1e-3", "exp_1e-3", "lin_", "lin_-1e-3", "lin_abc", "lin_0", "lin_inf"])
def test_a_rate_that_is_not_lin_of_a_positive_number_names_the_argument(value):
    with pytest.raises(ValueError, match="actor_learning_rate="):
        learning_rate_schedules({"actor_learning_rate": value})
    with pytest.raises(ValueError, match="learning_rate="):
        learning_rate_schedules({"learning_rate": value})
