from sb3_mpqdpg.mpqdpg.mpqdpg import MPQDPG, ornstein_uhlenbeck_noise
from sb3_mpqdpg.mpqdpg.policies import MlpPolicy, MPQDPGPolicy

__all__ = ["MPQDPG", "MPQDPGPolicy", "MlpPolicy", "ornstein_uhlenbeck_noise"]
