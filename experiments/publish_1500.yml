# publish.yml carried on to the paper's 1500 episodes (its Section V; R_av then over episodes 501-1500,
# the paper's [500, 1500]). Same name, variants and settings (inherited, nothing copied), so the same
# run folders: each run goes on from its final checkpoint at 1000 (in git), and publish.yml's report
# still reads episodes 1-1000. Report: `make results` (docs/results/publish_1500_report.md).
# Rows still improving at 1000 by publish.yml's flattening table come first (docs/results.md):
#   RT1 ddpg (evaluations), RT1 mpqdpg-n2-random, RT1 mpqdpg-n4, RT2 mpqdpg-n4, RT1 mpqdpg-n3, -n5, -n6, RT2 mpqdpg-n6.
extends: publish.yml
episodes: 1500
# RT2 DDPG seed 2 and RT2 n = 2 seed 1 cannot go on past 1000 (no checkpoint in git; the rebuild does not
# reproduce on this machine: docs/results.md, "Three runs cannot go on"). Seed 3, from episode 0, gives
# the issue's three seeds at 1500 to those two rows of the issue's minimum (DDPG, n = 2, n = 4 x RT1, RT2).
extra_seeds: {RT2/ddpg: [3], RT2/mpqdpg-n2: [3]}
