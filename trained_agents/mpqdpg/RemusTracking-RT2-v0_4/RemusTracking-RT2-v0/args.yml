env_kwargs:
  observation: tracking
  reward: log
