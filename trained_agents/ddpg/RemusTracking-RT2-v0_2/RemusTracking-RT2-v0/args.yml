env_kwargs:
  coefficient_uncertainty: 0.2
  current:
    direction_std: 0.17453292519943295
    model: gauss-markov
    speed: 0.2
    speed_std: 0.05
    time_constant: 60.0
  disturbance_probability: 0.5
  max_rudder_rate: 0.3490658503988659
  observation: tracking
  reward: log
  sensor_noise:
    psi: 0.03490658503988659
    r: 0.017453292519943295
    u: 0.05
    v: 0.05
    x: 0.5
    y: 0.5
  thrust_time_constant: 0.5
