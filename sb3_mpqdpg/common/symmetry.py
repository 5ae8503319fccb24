"""Training on a task's mirror symmetry: a replay buffer that mirrors part of every minibatch (ours).

Where an env has a reflection symmetry that flips the signs of some observation and action values
(``env.mirror_signs() -> (obs_signs, action_signs)``; the tracking env's port-starboard symmetry,
:meth:`envs.remus_tracking.RemusTrackingEnv.mirror_signs`), every stored transition ``(s, a, r, s')`` has a
mirror image ``(S s, A a, r, S s')`` that is a transition of the same env with the same reward. An
off-policy learner can train on both without collecting the second: :class:`MirroredReplayBuffer` stores
what the env gave and mirrors each sampled transition with probability ``mirror_probability``, so a
minibatch holds both sides of the task in proportion and the policy learns both turns from the experience of
either (symmetry as data augmentation: Abdolhosseini et al., "On Learning Symmetric Locomotion", 2019, whose
mirrored duplicates of every tuple this is, drawn at sampling time instead of stored).

The buffer knows nothing of the env beyond the two sign vectors; :func:`mirrored_replay_buffer` reads them from
an env (plain or vectorised) and gives the ``replay_buffer_class`` and ``replay_buffer_kwargs`` of any SB3
off-policy algorithm (MPQ-DPG, DDPG, TD3 alike). ``mirror_probability: p`` in a zoo config or a spec's
hyper-parameters does it (:func:`sb3_mpqdpg.zoo.load_hyperparams`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

from sb3_mpqdpg.common.validation import is_number


def _signs(name: str, signs: Any, space: spaces.Space) -> np.ndarray:
    values = np.asarray(signs, dtype=np.float32)
    if not isinstance(space, spaces.Box) or values.shape != space.shape or not np.all(np.abs(values) == 1.0):
        shape = getattr(space, "shape", None)
        raise ValueError(f"{name} must hold one sign (+1 or -1) per value of a Box of shape {shape}, got {signs!r}")
    return values


def check_mirror_probability(mirror_probability: Any) -> float:
    """``mirror_probability`` as a float if it is a probability in [0, 1], else a ValueError naming it."""
    if not (is_number(mirror_probability) and 0 <= mirror_probability <= 1):
        raise ValueError(f"mirror_probability must be a probability in [0, 1], got {mirror_probability!r}")
    return float(mirror_probability)


class MirroredReplayBuffer(ReplayBuffer):
    """SB3's ``ReplayBuffer`` whose samples are mirrored, each with probability ``mirror_probability``:
    observations, next observations and actions multiplied by their signs; rewards and dones as stored.

    :param observation_signs: +1 or -1 per observation value (the env's ``mirror_signs()[0]``)
    :param action_signs: +1 or -1 per action value, in the [-1, 1] scale the buffer stores (``mirror_signs()[1]``)
    :param mirror_probability: the probability that a sampled transition is mirrored (0.5: both sides alike)
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        device: th.device | str = "auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = False,
        handle_timeout_termination: bool = True,
        *,
        observation_signs: Any,
        action_signs: Any,
        mirror_probability: float = 0.5,
    ):
        self.observation_signs = _signs("observation_signs", observation_signs, observation_space)
        self.action_signs = _signs("action_signs", action_signs, action_space)
        self.mirror_probability = check_mirror_probability(mirror_probability)
        super().__init__(buffer_size, observation_space, action_space, device=device, n_envs=n_envs,
                         optimize_memory_usage=optimize_memory_usage,
                         handle_timeout_termination=handle_timeout_termination)  # fmt: skip

    def _get_samples(self, batch_inds: np.ndarray, env: VecNormalize | None = None) -> ReplayBufferSamples:
        if env is not None and getattr(env, "norm_obs", False):  # a normalised value's sign is not the value's
            raise ValueError("MirroredReplayBuffer cannot mirror observations normalised by VecNormalize (norm_obs)")
        samples = super()._get_samples(batch_inds, env)
        mirrored = np.random.random(len(batch_inds)) < self.mirror_probability  # SB3's buffers draw from np.random
        flip_obs = self.to_torch(np.where(mirrored[:, None], self.observation_signs, np.float32(1.0)))
        flip_actions = self.to_torch(np.where(mirrored[:, None], self.action_signs, np.float32(1.0)))
        return samples._replace(
            observations=samples.observations * flip_obs,
            actions=samples.actions * flip_actions,
            next_observations=samples.next_observations * flip_obs,
        )


def mirrored_replay_buffer(env: Any, mirror_probability: float = 0.5) -> dict[str, Any]:
    """``replay_buffer_class`` and ``replay_buffer_kwargs`` for an SB3 off-policy algorithm on ``env`` (a Gymnasium
    env, wrapped or not, or a VecEnv of them), from its ``mirror_signs()``."""
    mirror_probability = check_mirror_probability(mirror_probability)
    if isinstance(env, VecEnv):
        if not env.has_attr("mirror_signs"):
            raise ValueError(f"mirror_probability needs an env with mirror_signs(), got a {type(env).__name__} without")
        observation_signs, action_signs = env.env_method("mirror_signs", indices=0)[0]
    else:
        mirror = getattr(env.unwrapped, "mirror_signs", None)
        if mirror is None:
            raise ValueError(f"mirror_probability needs an env with mirror_signs(), got {env.unwrapped!r}")
        observation_signs, action_signs = mirror()
    kwargs = dict(observation_signs=np.asarray(observation_signs).tolist(), action_signs=np.asarray(action_signs).tolist(),
                  mirror_probability=mirror_probability)  # fmt: skip
    return {"replay_buffer_class": MirroredReplayBuffer, "replay_buffer_kwargs": kwargs}
