# The paper's full protocol (Section V): 1500 episodes x 1000 steps, 5 seeds, DDPG and MPQ-DPG n = m = 2..6
# on RT1 and RT2, plus the EABE ablation (random critic selection) for n = 2 and 3.
# 5 x (6 x 2 + 2 x 2) = 80 runs of 1.5 M steps: about 2.5 h each on one core here. Hyper-parameters: zoo_configs/.
name: paper
episodes: 1500
seeds: [0, 1, 2, 3, 4]
trajectories: [RT1, RT2]
baseline: ddpg
checkpoint_every: 10
eval_every: 10
eval_episodes: 3
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}}
  mpqdpg-n3: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 3, n_critics: 3}}
  mpqdpg-n4: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4}}
  mpqdpg-n5: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 5, n_critics: 5}}
  mpqdpg-n6: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 6, n_critics: 6}}
  mpqdpg-n2-random: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2, critic_selection: random}}
  mpqdpg-n3-random: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 3, n_critics: 3, critic_selection: random}}
