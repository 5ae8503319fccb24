"""The learning algorithms the scripts know by name: one table for the runner, evaluate, export and diagnostics.

``mpqdpg`` is :class:`~sb3_mpqdpg.MPQDPG`; ``ddpg_paper`` is :class:`~sb3_mpqdpg.baselines.PaperDDPG` (SB3's DDPG
with the paper's two learning rates and critic L2); ``ddpg`` and ``td3`` are SB3's own, as they are. The zoo
launcher adds the first two to rl_zoo3's own table (:func:`sb3_mpqdpg.zoo.register_with_zoo`).
"""

from __future__ import annotations

from typing import Any

#: the names, in the order the docs list them
ALGORITHM_NAMES = ("mpqdpg", "ddpg_paper", "ddpg", "td3")


def algorithm_class(name: str) -> Any:
    """The SB3 algorithm class of ``name`` (imported on first use: specs are read without torch)."""
    if name not in ALGORITHM_NAMES:
        raise ValueError(f"unknown algorithm {name!r}: use one of {ALGORITHM_NAMES}")
    from stable_baselines3 import DDPG, TD3

    from sb3_mpqdpg.baselines import PaperDDPG
    from sb3_mpqdpg.mpqdpg import MPQDPG

    return {"mpqdpg": MPQDPG, "ddpg_paper": PaperDDPG, "ddpg": DDPG, "td3": TD3}[name]
