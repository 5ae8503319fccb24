# One change at a time against the paper-faithful MPQ-DPG n = 2 and DDPG, on RT1 (any configuration
# that learns better is reported beside the paper-faithful one, never instead of it), each measured:
# - reward scale 0.01: per-step rewards reach -800 far from the path, so Q values near -8e4 must be
#   learned from a last layer initialised at +-3e-3 (the totals stay reported in the paper's units);
# - OU noise with SB3's dt = 1e-2 (a slowly drifting process) instead of the DDPG paper's dt = 1;
# - a position box of +-60 m instead of +-30 m, so that a vehicle far off the path is not clipped;
# - (ours, not among the issue's three) actors with a linear output bounded by inverting gradients
#   (Hausknecht and Stone 2016) instead of tanh: every failing MPQ-DPG run had actors stuck at their
#   tanh bounds, where a tanh output has no gradient left to come back with.
# 1000 episodes, as publish.yml (Table I's budget and window), so that each lever's row stands beside
# the paper-faithful rows over the same episodes; the pilot showed MPQ-DPG n = 2 still coming down at 600.
# The ddpg / mpqdpg-n2 rows are publish.yml's runs of the same configuration (their folders copied in).
# RT2: only the inverting-gradients lever (it held the best MPQ-DPG R_av on RT1, seed 0), beside the
# two reference rows; the other levers stay on RT1.
name: learns_better
episodes: 1000
seeds: [0, 1, 2]
trajectories: [RT1, RT2]
baseline: ddpg
checkpoint_every: 10
eval_every: 10
eval_episodes: 3
snapshot_every: 100     # as publish.yml, for `diagnostics --snapshots`
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml}
  ddpg-reward-x0.01: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml, reward_scale: 0.01, trajectories: [RT1]}
  mpqdpg-n2-reward-x0.01: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, reward_scale: 0.01, trajectories: [RT1]}
  mpqdpg-n2-ou-dt0.01: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {noise_dt: 0.01}, trajectories: [RT1]}
  mpqdpg-n2-box60: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, env_kwargs: {position_bounds: [[-60, 60], [-60, 60]]}, trajectories: [RT1]}
  mpqdpg-n2-inverting-gradients: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {action_bounding: inverting-gradients}}
