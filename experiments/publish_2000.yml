# publish_1500.yml carried on to 2000 episodes for the rows of the issue's minimum (3 seeds x {DDPG, n = 2,
# n = 4} x {RT1, RT2}) whose curve had not flattened at the paper's 1500 by the report's flattening table
# (docs/results.md, "publish_1500.yml: Table I at the paper's 1500 episodes"): RT1 n = 4 (evaluations 0.78),
# RT2 n = 4 (evaluations 0.79), RT2 n = 2 (training 0.66 on seeds 0, 2, 3). Same name, so the same run folders:
# each run goes on from its final checkpoint at 1500 (in git), and publish_1500.yml's report still reads
# episodes 1-1500. R_av then over episodes 667-2000 (the last two-thirds, as the paper's [500, 1500] of 1500).
# Ours, not the paper's: DDPG stays at 1500 (flattened on both trajectories, 0.92 / 0.91 and 0.93 / 0.90), so
# IR_n compares each row's last two-thirds, DDPG's 501-1500 against MPQ-DPG's 667-2000. RT1 n = 2 (flat, stuck
# at its bounds on seeds 0 and 1) and n = 3, 5, 6 and the ablation are not carried on.
# Report: `make results` (docs/results/publish_2000_report.md).
extends: publish_1500.yml
episodes: 2000
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml, episodes: 1500}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}, trajectories: [RT2]}
  mpqdpg-n4: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4}}
