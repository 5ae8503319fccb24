# The paper-faithful runs docs/results.md publishes: 3 seeds x {DDPG, MPQ-DPG n = 2, n = 4} x {RT1, RT2},
# the EABE ablation for n = 2 on RT1, and n = 3, 5, 6 on one seed each. Every row runs to the paper's
# 1500 episodes (Table I: `report experiments/publish.yml --episodes 1500`); the rows whose curve had not
# flattened by then (the report's flattening table at 1500) run on to their own budget:
# - RT1 n = 4 to 2000 (evaluations 0.78 at 1500), RT2 n = 2 to 2000 (training 0.66 on seeds 0, 2, 3);
# - RT2 n = 4 to 2500 (its learning seeds, 0 and 2, still improving at 2000: 0.60 training / 0.36 evaluations).
# DDPG, flattened at 1500 on both trajectories (0.92 / 0.91 and 0.93 / 0.90), stays there, so IR_n compares each
# row's own last two-thirds (ours, not the paper's): DDPG's 501-1500 against, say, RT2 n = 4's 834-2500.
# RT2's DDPG and n = 2 rows have a seed 3 (extra_seeds), trained from episode 0, in place of their seed 2
# and seed 1 whose checkpoints at 1000 were lost: those two stay at 1000 and a row holds the seeds that
# reach its budget. `report_episodes` also reports the spec read to 1000 and 1500 episodes a row
# (`make results`: docs/results/publish_1000_report.md, publish_1500_report.md; the full budgets:
# publish_report.md).
name: publish
episodes: 1500
seeds: [0, 1, 2]
trajectories: [RT1, RT2]
baseline: ddpg
checkpoint_every: 10
eval_every: 10
eval_episodes: 3
snapshot_every: 100     # the policy every 100 episodes (weights only), for `diagnostics --snapshots`
extra_seeds: {RT2/ddpg: [3], RT2/mpqdpg-n2: [3]}
report_episodes: [1000, 1500]
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}, episodes: {RT2: 2000}}
  mpqdpg-n4: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4}, episodes: {RT1: 2000, RT2: 2500}}
  mpqdpg-n2-random:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2, critic_selection: random}, trajectories: [RT1]}
  mpqdpg-n3: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 3, n_critics: 3}, seeds: [0]}
  mpqdpg-n5: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 5, n_critics: 5}, seeds: [0]}
  mpqdpg-n6: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 6, n_critics: 6}, seeds: [0]}
