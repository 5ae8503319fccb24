"""sb3-mpqdpg: MPQ-DPG (Shi, Song, Wu and Chen, IEEE TNNLS) as a Stable-Baselines3 algorithm.

Importing this package also registers the REMUS tracking environments (``RemusTracking-v0``,
``RemusTracking-RT1-v0``, ``RemusTracking-RT2-v0``) with Gymnasium.
"""

import envs  # noqa: F401  (registers the RemusTracking ids)
from sb3_mpqdpg.mpqdpg import MPQDPG, MlpPolicy, MPQDPGPolicy
from sb3_mpqdpg.version import __version__

__all__ = ["MPQDPG", "MPQDPGPolicy", "MlpPolicy", "__version__"]
