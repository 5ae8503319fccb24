env_kwargs:
  observation: tracking
  precision_scale: 0.5
  reward: log
