# The runs docs/results.md publishes (issue 6): 3 seeds x {DDPG, MPQ-DPG n = 2, n = 4} x {RT1, RT2},
# plus the EABE ablation for n = 2 on RT1. `episodes` is a placeholder until the pilot shows where the
# curves flatten (the earlier throw-away pilot: DDPG began to track after ~200 episodes).
name: publish
episodes: 600
seeds: [0, 1, 2]
trajectories: [RT1, RT2]
baseline: ddpg
checkpoint_every: 10
eval_every: 10
eval_episodes: 3
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}}
  mpqdpg-n4: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4}}
  mpqdpg-n2-random:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2, critic_selection: random}, trajectories: [RT1]}
