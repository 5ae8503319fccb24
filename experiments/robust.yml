# Robust agents: the best learned configuration of experiments/tracking.yml (SB3's DDPG under the tracking
# formulation, zoo_configs/ddpg.yml) trained under the robustness suite's combined scenario (`scenario: combined`:
# its env options, envs/scenarios.py, docs/environment.md), drawn anew at every reset: a 0.2 m/s current in a
# random direction, slowly varying (Gauss-Markov, 60 s, 0.05 m/s and 10 deg standard deviations); every
# hydrodynamic coefficient scaled in [0.8, 1.2]; the suite's sensor noise (0.5 m, 2 deg, 0.05 m/s, 1 deg/s); the rudder at 20 deg/s; a 0.5 s
# thruster lag. Its periodic evaluations run under the same randomisation.
# - ddpg-randomised: from scratch, 150 episodes.
# - ddpg-finetuned: the published DDPG agents of the tracking formulation (trained_agents/ddpg/*_1, nominal)
#   trained on under the same randomisation for 100 episodes (its weights; a new replay buffer and optimizer),
#   gently: a learning rate of 1e-4, the first 10 episodes only filling the buffer, OU noise of 0.1. With the
#   zoo config's 1e-3, 64 and 0.32 it lost its tracking at once (20 episodes: RMS 3.5 m where it started at 1.2 m).
# Screening, one disturbance at a time, SB3's DDPG from scratch for 60 episodes (its still-water runs track by
# episode 50: -466.9, -281.2 at 50 and 60 on seed 0), to find what keeps ddpg-randomised from learning:
# - ddpg-current: the current-0.2 scenario (a constant 0.2 m/s current, its direction drawn per episode);
# - ddpg-sensor-noise: the sensor-noise scenario (the policy sees noisy measurements, the reward the truth);
# - ddpg-actuators: the rudder at 20 deg/s and the 0.5 s thruster lag (the actuators' state is not observed).
# Each alone delays learning and leaves a worse policy at 60 episodes (evaluations under the same disturbance, eval
# RMS error): actuators -1 337.5 at 50 and -1 977.3 at 60 (1.1 m); sensor noise -3 479.8 and -7 021.8 (1.5, 2.5 m);
# the current -3 816.3 at 60 (1.8 m), -422 190.4 at 50. No single one is the blocker: together they compound.
# - td3-finetuned: the curriculum of the marine-RL anchors (still water first, then the disturbances), with SB3's
#   TD3 (its delayed actor updates and smoothed targets against the critic's drift that ddpg-finetuned showed, and
#   the best agent under `combined` of the still-water ones), from the published TD3 agents, with ddpg-finetuned's
#   gentle settings and a 100-episode buffer: ten episodes hold only ten draws of the current and coefficients.
#   Worse from the first updates, as ddpg-finetuned: RT1 -1 589.1 at episode 10 (before any update) to -3 410.8 at
#   20, then -2 166.7 to -3 663.4 up to 100; RT2 -2 513.3 to -205 951.9 at 20 and -118 452.9 at 100. Its final RT1
#   policy has lost still-water tracking too (-1 672.4 on the 20 starts in still water, the agent it started from
#   -188.2): the actor followed a critic that was re-learning its values under the disturbances.
# - td3-finetuned-warmup: td3-finetuned with the actor held for its first 20 episodes of updates (critic_warmup:
#   the critics and target networks learn first). RT1: -1 589.1 while the actor is held (episodes 10-30), then
#   -2 777.0 ten episodes after it learns again and -2 324.1 to -2 983.6 up to 100: a critic that has re-learned its
#   values under the disturbances still leads the actor away. RT2 not run.
# - ddpg-mixed: ddpg-randomised with half its episodes in still water (env option disturbance_probability 0.5:
#   each reset draws whether the episode has the combined disturbances), from scratch, 150 episodes: the
#   still-water episodes teach it to track at the rate of the still-water runs, the others what the disturbances
#   do. Evaluated under the disturbances on every start, as the other variants. It learns where ddpg-randomised
#   did not, but not far, and swings: best -4 332.2 on RT1 at episode 110 (-444 350.3 at 120) and -17 797.1 on RT2
#   at 130 (-332 904.2 at 150); the still-water agents score -1 589.1 to -1 966.5 and -2 513.3 to -4 139.8 under
#   the same disturbances. Its best policies are the published robust agents (trained_agents/ddpg/*_2).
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
  ddpg-randomised: {algo: ddpg, conf: zoo_configs/ddpg.yml, scenario: combined}
  ddpg-mixed:
    {algo: ddpg, conf: zoo_configs/ddpg.yml, scenario: combined, env_kwargs: {disturbance_probability: 0.5}}
  ddpg-finetuned:
    algo: ddpg
    conf: zoo_configs/ddpg.yml
    scenario: combined
    init_from: "trained_agents/ddpg/{env_id}_1/{env_id}.zip"
    episodes: 100
    hyperparams: {learning_rate: 0.0001, learning_starts: 10000, noise_std: 0.1}
  ddpg-current: {algo: ddpg, conf: zoo_configs/ddpg.yml, scenario: current-0.2, episodes: 60, trajectories: [RT1]}
  ddpg-sensor-noise: {algo: ddpg, conf: zoo_configs/ddpg.yml, scenario: sensor-noise, episodes: 60, trajectories: [RT1]}
  ddpg-actuators:
    {algo: ddpg, conf: zoo_configs/ddpg.yml, env_kwargs: {max_rudder_rate: 0.3490658503988659, thrust_time_constant: 0.5}, episodes: 60, trajectories: [RT1]}
  td3-finetuned:
    algo: td3
    conf: zoo_configs/td3.yml
    scenario: combined
    init_from: "trained_agents/td3/{env_id}_1/{env_id}.zip"
    episodes: 100
    hyperparams: {learning_rate: 0.0001, learning_starts: 10000, noise_std: 0.1, buffer_size: 100000}
  td3-finetuned-warmup:
    algo: td3
    conf: zoo_configs/td3.yml
    scenario: combined
    init_from: "trained_agents/td3/{env_id}_1/{env_id}.zip"
    episodes: 100
    critic_warmup: 20000
    hyperparams: {learning_rate: 0.0001, learning_starts: 10000, noise_std: 0.1, buffer_size: 100000}
