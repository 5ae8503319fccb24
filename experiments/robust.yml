# A robust agent: the best learned configuration of experiments/tracking.yml (SB3's DDPG under the tracking
# formulation, zoo_configs/ddpg.yml) trained under domain randomisation over everything the robustness suite
# varies (envs/scenarios.py, docs/environment.md): at every reset a current of 0 to 0.5 m/s in a random
# direction, slowly varying (Gauss-Markov, 60 s, 0.05 m/s and 10 deg standard deviations); every hydrodynamic
# coefficient scaled in [0.6, 1.4]; the suite's sensor noise (0.5 m, 2 deg, 0.05 m/s, 1 deg/s); the rudder at
# 20 deg/s; a 0.5 s thruster lag. Its periodic evaluations run under the same randomisation.
# Evaluated beside every controller: python -m sb3_mpqdpg.robustness (docs/results.md, Robustness).
name: robust
episodes: 150
seeds: [0]
trajectories: [RT1, RT2]
checkpoint_every: 10
eval_every: 10
eval_episodes: 20
eval_seed: 0
env_kwargs: {observation: tracking, reward: log}
variants:
  ddpg-randomised:
    algo: ddpg
    conf: zoo_configs/ddpg.yml
    env_kwargs:
      current: {speed: [0.0, 0.5], model: gauss-markov, time_constant: 60.0, speed_std: 0.05, direction_std: 0.174533}
      coefficient_uncertainty: 0.4
      sensor_noise: {x: 0.5, y: 0.5, psi: 0.034907, u: 0.05, v: 0.05, r: 0.017453}
      max_rudder_rate: 0.349066
      thrust_time_constant: 0.5
