"""SB3's DDPG configured as the MPQ-DPG paper compares it.

SB3's ``DDPG`` takes one learning rate for actor and critic and no critic-only weight decay; the
paper (Appendix B, the DDPG settings it shares with MPQ-DPG) uses Adam with 1e-4 for the actor,
1e-3 for the critic and L2 1e-2 on the critic only. :class:`PaperDDPG` is SB3's ``DDPG``, training
loop untouched, with those two settings added. The zoo knows it as ``ddpg_paper``; ``ddpg`` stays
SB3's own.
"""

from __future__ import annotations

from typing import Any

from stable_baselines3 import DDPG
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import FloatSchedule, update_learning_rate


class PaperDDPG(DDPG):
    """SB3's DDPG with a separate actor learning rate and an L2 weight decay on the critic only.

    :param learning_rate: the critic's learning rate (1e-3, as the paper's)
    :param actor_learning_rate: the actor's learning rate (1e-4); a float or a schedule
    :param critic_weight_decay: L2 weight decay of the critic's Adam (1e-2)
    :param kwargs: everything else as SB3's ``DDPG``
    """

    def __init__(self, policy, env, learning_rate: float | Schedule = 1e-3, actor_learning_rate: float | Schedule = 1e-4,
                 critic_weight_decay: float = 1e-2, _init_setup_model: bool = True, **kwargs: Any):  # fmt: skip
        if critic_weight_decay < 0:
            raise ValueError(f"critic_weight_decay must be >= 0, got {critic_weight_decay!r}")
        self.actor_learning_rate = actor_learning_rate
        self.critic_weight_decay = critic_weight_decay
        super().__init__(policy, env, learning_rate=learning_rate, _init_setup_model=False, **kwargs)
        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        super()._setup_model()
        self.actor_lr_schedule = FloatSchedule(self.actor_learning_rate)
        update_learning_rate(self.actor.optimizer, self.actor_lr_schedule(1.0))
        for group in self.critic.optimizer.param_groups:
            group["weight_decay"] = self.critic_weight_decay

    def _update_learning_rate(self, optimizers) -> None:
        # TD3.train passes [actor.optimizer, critic.optimizer]: the critic follows learning_rate,
        # the actor its own schedule
        super()._update_learning_rate([o for o in optimizers if o is not self.actor.optimizer])
        actor_lr = self.actor_lr_schedule(self._current_progress_remaining)
        update_learning_rate(self.actor.optimizer, actor_lr)
        self.logger.record("train/actor_learning_rate", actor_lr)

    def _excluded_save_params(self) -> list[str]:
        return super()._excluded_save_params() + ["actor_lr_schedule"]  # noqa: RUF005
