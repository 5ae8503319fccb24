env_kwargs:
  observation: tracking
  precision_scale: 0.5
  random_min_radius: 6.5
  random_radius_law: curvature
  reward: log
