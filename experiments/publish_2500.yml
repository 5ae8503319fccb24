# publish_2000.yml carried on to 2500 episodes for RT2 n = 4, whose seeds that learn (0 and 2) still read
# "still improving" at 2000 by their own curves (seed 0: 0.60 training / 0.36 evaluations; seed 1 stuck at
# its bounds, flat at -1.76M, holds the row's seed average flat): docs/results.md, "publish_2000.yml".
# Same name, so the same run folders: each n = 4 run goes on from its final checkpoint at 2000 (in git), and
# publish_2000.yml's report still reads episodes 1-2000. R_av then over episodes 834-2500 (the last two-thirds).
# Ours, not the paper's: RT2 only; DDPG stays at 1500 and n = 2 at 2000 (publish_2000.yml's lengths), so the
# report holds RT2's three rows of the issue's minimum, IR_n comparing each row's own last two-thirds.
# RT1 n = 4 is not carried on: seeds 0 and 2 flattened by 2000, seed 1 getting worse.
# Report: `make results` (docs/results/publish_2500_report.md).
extends: publish_2000.yml
episodes: 2500
trajectories: [RT2]
variants:
  ddpg: {algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml, episodes: 1500}
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 2, n_critics: 2}, episodes: 2000}
  mpqdpg-n4: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4}}
