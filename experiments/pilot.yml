# Pilot (one seed): how many episodes do the learning curves need to flatten? RT1, DDPG and MPQ-DPG n = 2,
# paper-faithful settings, and one measured alternative. Its curves set `episodes` of publish.yml.
name: pilot
episodes: 1500
seeds: [0]
trajectories: [RT1]
baseline: ddpg
checkpoint_every: 10
eval_every: 10
eval_episodes: 3
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}}
  # one measured alternative beside the paper-faithful runs (see learns_better.yml): rewards x 0.01 for learning
  mpqdpg-n2-reward-x0.01: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}, reward_scale: 0.01}
