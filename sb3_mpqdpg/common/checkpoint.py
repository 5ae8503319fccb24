"""Checkpoints between two steps, so that a resumed run lacks neither a transition nor a gradient step."""

from __future__ import annotations

import os

from stable_baselines3.common.callbacks import BaseCallback


class StepCheckpointCallback(BaseCallback):
    """Save the model and its replay buffer every ``save_freq`` steps, between two steps.

    SB3's ``CheckpointCallback`` saves from ``on_step``, before the step's transition is stored and trained on,
    so a run resumed from it lacks that transition. This one saves at the start of the next rollout instead:
    the checkpoint of step k holds k transitions and every gradient step taken up to k, as an uninterrupted run
    has them then. Files: ``<name_prefix>_<k>_steps.zip`` and ``<name_prefix>_replay_buffer_<k>_steps.pkl``,
    CheckpointCallback's names; and once more when training ends, so the last steps are never lost.
    """

    def __init__(self, save_freq: int, save_path: str, name_prefix: str = "rl_model", verbose: int = 0):
        super().__init__(verbose)
        if not (isinstance(save_freq, int) and save_freq >= 1):
            raise ValueError(f"save_freq must be an integer >= 1, got {save_freq!r}")
        self.save_freq, self.save_path, self.name_prefix = save_freq, save_path, name_prefix
        self._saved_at = 0  # the steps of the last checkpoint (or where training began)

    def _on_training_start(self) -> None:
        self._saved_at = self.num_timesteps

    def _save(self) -> None:
        os.makedirs(self.save_path, exist_ok=True)
        steps = self.num_timesteps
        self.model.save(os.path.join(self.save_path, f"{self.name_prefix}_{steps}_steps.zip"))
        self.model.save_replay_buffer(os.path.join(self.save_path, f"{self.name_prefix}_replay_buffer_{steps}_steps.pkl"))
        self._saved_at = steps

    def _on_rollout_start(self) -> None:  # a multiple of save_freq passed since the last checkpoint
        if self.num_timesteps // self.save_freq > self._saved_at // self.save_freq:
            self._save()

    def _on_training_end(self) -> None:  # the last steps too, after their gradient steps
        if self.num_timesteps != self._saved_at:
            self._save()

    def _on_step(self) -> bool:
        return True
