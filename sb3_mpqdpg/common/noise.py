"""Exploration noise: one scale per action channel (:func:`noise_sigma`) and noise that anneals (ours:
``noise_anneal`` in a zoo config or a spec's hyper-parameters).

The paper explores with one Ornstein-Uhlenbeck process for the whole run (sigma 0.32, theta 0.15, dt 1: a
stationary standard deviation of 0.58 of the action range). Noise that large keeps the vehicle off the path: the
replay buffer then holds few transitions from where a deterministic policy settles, a few centimetres from the
reference. :class:`AnnealedActionNoise` keeps any SB3 ``ActionNoise`` as it is up to a step and then scales its
samples down linearly to a final fraction, so early exploration is the paper's and late training sees the path.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.noise import ActionNoise

from sb3_mpqdpg.common.validation import is_finite_number, is_number, is_whole_number


def noise_sigma(noise_std: Any, n_actions: int) -> np.ndarray:
    """``noise_std`` as one scale per action channel: a number (every channel) or a sequence of ``n_actions``
    numbers >= 0 (ours: e.g. ``[0.08, 0.32]`` explores the thrust with a quarter of the rudder's noise)."""
    values = np.atleast_1d(np.asarray(noise_std, dtype=object))
    if values.ndim != 1 or len(values) not in (1, n_actions) or not all(is_finite_number(v) and v >= 0 for v in values):
        raise ValueError(f"noise_std must be a number >= 0 or a list of {n_actions} (one per action), got {noise_std!r}")
    return np.asarray(values, dtype=float) * np.ones(n_actions)


#: the keys of ``noise_anneal``
ANNEAL_KEYS = ("start", "end", "final_scale")


class AnnealedActionNoise(ActionNoise):
    """``base``'s samples times a factor: 1 for the first ``start`` samples, then falling linearly to
    ``final_scale`` at sample ``end``, and ``final_scale`` after it.

    Samples are counted as they are drawn: one per environment step with one env (SB3's off-policy algorithms
    add the noise to the uniform actions of ``learning_starts`` too), so ``start`` and ``end`` are env steps
    (1 000 an episode here). The count is part of the noise's
    state, saved with the model: a resumed run goes on where it stopped. ``reset`` resets ``base`` (an OU
    process at the end of an episode), not the count.

    :param base: the noise to scale (e.g. :func:`sb3_mpqdpg.mpqdpg.ornstein_uhlenbeck_noise`)
    :param start: samples drawn at full scale (a whole number >= 0)
    :param end: the sample from which ``final_scale`` holds (a whole number >= ``start``)
    :param final_scale: the last factor, in [0, 1]
    """

    def __init__(self, base: ActionNoise, start: int, end: int, final_scale: float) -> None:
        super().__init__()
        if not isinstance(base, ActionNoise):
            raise ValueError(f"base must be an SB3 ActionNoise, got {base!r}")
        for name, value in (("start", start), ("end", end)):  # 5e4 from YAML is a float: whole numbers pass
            if not is_whole_number(value):
                raise ValueError(f"noise_anneal's {name} must be a whole number >= 0 (samples), got {value!r}")
        if end < start:
            raise ValueError(f"noise_anneal's end must be >= its start, got start={start}, end={end}")
        if not (is_number(final_scale) and 0.0 <= final_scale <= 1.0):
            raise ValueError(f"noise_anneal's final_scale must be a number in [0, 1], got {final_scale!r}")
        self.base, self.start, self.end, self.final_scale = base, int(start), int(end), float(final_scale)
        self.samples = 0

    def scale(self) -> float:
        """The factor of the next sample."""
        if self.samples >= self.end:
            return self.final_scale
        if self.samples <= self.start:
            return 1.0
        return 1.0 + (self.final_scale - 1.0) * (self.samples - self.start) / (self.end - self.start)

    def __call__(self) -> np.ndarray:
        factor = self.scale()
        self.samples += 1
        return factor * self.base()

    def reset(self) -> None:
        self.base.reset()

    def __repr__(self) -> str:
        return f"AnnealedActionNoise({self.base!r}, start={self.start}, end={self.end}, final_scale={self.final_scale})"


def annealed(noise: ActionNoise | None, anneal: Any) -> AnnealedActionNoise:
    """``noise`` under a ``noise_anneal`` hyper-parameter, ``{"start": S, "end": E, "final_scale": F}``."""
    if noise is None:
        raise ValueError("noise_anneal needs an exploration noise (noise_type and noise_std)")
    if not isinstance(anneal, dict) or set(anneal) != set(ANNEAL_KEYS):
        raise ValueError(f"noise_anneal must be a mapping with the keys {ANNEAL_KEYS}, got {anneal!r}")
    return AnnealedActionNoise(noise, anneal["start"], anneal["end"], anneal["final_scale"])
