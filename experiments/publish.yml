# The runs docs/results.md publishes: 3 seeds x {DDPG, MPQ-DPG n = 2, n = 4} x {RT1, RT2},
# plus the EABE ablation for n = 2 on RT1. `episodes` comes from experiments/pilot.yml (RT1, seed 0):
# DDPG's curve read flat from about episode 300, MPQ-DPG n = 2's from about 800 (the report's
# flattening table at 1000 episodes; docs/results.md). Runs whose curve has not flattened by then go
# on to 1500 episodes under experiments/publish_1500.yml (finished runs keep their final checkpoint).
# n = 3, 5, 6 (the issue: "as compute allows"): one seed each, after the 21 runs above.
name: publish
episodes: 1000
seeds: [0, 1, 2]
trajectories: [RT1, RT2]
baseline: ddpg
checkpoint_every: 10
eval_every: 10
eval_episodes: 3
snapshot_every: 100     # the policy every 100 episodes (weights only), for `diagnostics --snapshots`
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}}
  mpqdpg-n4: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4}}
  mpqdpg-n2-random:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2, critic_selection: random}, trajectories: [RT1]}
  mpqdpg-n3: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 3, n_critics: 3}, seeds: [0]}
  mpqdpg-n5: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 5, n_critics: 5}, seeds: [0]}
  mpqdpg-n6: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 6, n_critics: 6}, seeds: [0]}
