# Learned agents that track: MPQ-DPG with the tracking formulation (ours, docs/environment.md), screened
# one lever at a time on RT1, then on RT2. Every variant uses the tracking observation (body-frame errors to
# the reference now and 1, 5, 10, 20, 30 periods ahead, the reference's velocity, u, v, r, relative heading)
# and trains on -log(1 + cost_scale * cost) (cost = eq. (15)'s per-step cost); every total the runner, the
# report and the evaluations print stays in eq. (15)'s units.
# Evaluations: the deterministic policy on reset(seed=0..19), the 20 starts of the classical controllers'
# table (python -m sb3_mpqdpg.evaluate los-pid nmpc --episodes 20 --seed 0), every 10 episodes.
# The goal: the median of a run's evaluations over episodes 100-150 better than LOS-PID's mean on the same
# starts (python -m sb3_mpqdpg.experiments goal experiments/tracking.yml).
# Levers, each against mpqdpg-n2 (the paper's hyper-parameters):
# - cost10: cost_scale 10, so the log compresses costs above 0.1 per step instead of above 1: a steeper
#   reward near the path, where a 0.4 m offset costs 0.16 a step.
# - buffer100k: a replay buffer of 100 episodes instead of the paper's 10, against forgetting: the pilots'
#   evaluations swung by 2x between checkpoints 25 episodes apart.
# - fine0.5 and integral10: against the steady offset. An agent of cost10 at 100 episodes sat 0.29 m off the
#   path on every one of the 20 starts after its transient (LOS-PID: 0.05 m), its cost's largest part. fine0.5
#   gives the error now a second time over 0.5 m (resolution near the path); integral10 gives the error's
#   exponential average over 10 s (integral action).
# - ou0.16: the OU noise's sigma halved. With the paper's sigma 0.32, theta 0.15 and dt 1 the noise's stationary
#   standard deviation is 0.32 / sqrt(2 * 0.15) = 0.58 of the action range: the buffer holds few transitions near
#   the path with actions near the policy's, where a critic must resolve a 0.3 m offset.
# - avg1e-4: the deterministic policy acts with an exponential moving average of the actors' weights
#   (MPQDPG(actor_averaging=1e-4), a time constant of ~10 episodes); training is that of mpqdpg-n2, to the
#   bit. The reference's seed 0 scored -188.4 at 70 episodes, LOS-PID's level, and -793 at 100: its best
#   policy tracks, its evaluations swing. A run with actor_averaging also evaluates its live actors
#   (eval_live.csv): mpqdpg-n2's evaluations again, on the same seed.
# - fine0.5-avg1e-4: the two together; stopped at 100 episodes on seed 1, whose live actors (fine0.5's
#   training) had not come below -1.6e4 by then.
# The chosen configuration, avg1e-4, runs on RT2 and on a third seed.
# Levers over avg1e-4, against the gap it leaves (the error once settled, evaluations that still swing):
# - avg1e-4-l2e-3: the critics' L2 at 1e-3 instead of the paper's 1e-2 (SB3's DDPG, with none, comes closer
#   on RT1); a weight penalty that strong flattens the critics' action gradient near the path.
# - avg1e-4-ou0.16: ou0.16's halved noise over avg1e-4; stopped at 125 episodes on seed 0, not learned by then.
# - avg1e-4-anneal: the paper's noise for 50 episodes, then scaled down linearly to a quarter by episode 100
#   (noise_anneal, ours). The published agent's cost is in the settled phase: after 20 s its RMS error on RT1's
#   20 starts is 0.20 m (LOS-PID 0.07, DDPG 0.11) while it beats LOS-PID on the transient; with the paper's
#   noise all through, the buffer holds few transitions from that close to the path.
# - avg1e-4-actor1e-3: the actors' learning rate at the critics' 1e-3 (the paper: 1e-4; SB3's DDPG, which
#   settles closer to the path, uses 1e-3 for both): an actor that follows its critic's optimum faster.
# - avg1e-4-target0.005: target networks (MPQDPG(target_tau=0.005), ours; SB3's DDPG's tau) for the bootstrap
#   values. Lower critic L2 and lower noise (fixed or annealed) each made learning slower or less stable;
#   the paper's MPQ-DPG has no other stabiliser, and DDPG, with target networks, settles closer to the path.
# None of the five was kept (x LOS-PID, median 100-150; avg1e-4: 1.42, 1.29): l2e-3 1.44 and seed 1 not learned
# by episode 80 (stopped); anneal 2.50, 1.50; actor1e-3 1.95; target0.005 2.19 (seed 0 only, the rest not run).
# - avg1e-4-thrust0.08: the thrust channel's OU sigma at 0.08 (stationary std 0.15 of the range, 13 N), the
#   rudder's at the paper's 0.32. The published agent's settled error on RT1 is along-track (a lag growing to
#   0.44 m as the reference slows to 0.9 m/s; cross-track as LOS-PID's), and it needs 1-7 N of the 86 N thrust
#   range where the paper's noise has a stationary std of 50 N: the buffer holds little of the thrust near
#   the one that keeps pace. Carried on to 300 episodes (the stretch goal's budget): its evaluations over
#   episodes 130-150 were its steadiest, -200 to -229 on both seeds.
# - avg1e-4-300: avg1e-4 itself to 300 episodes, the reference for thrust0.08's 300 (its first 150 episodes are
#   avg1e-4's run, to rounding).
# - avg1e-4-cubic: the env's thrust_map="cubic" (ours): the thrust is 86 (c / 86)^3 of the first action c, so
#   the policy's output and its noise move the thrust 2-6 times more finely at 1-7 N (docs/environment.md).
# - avg1e-4-ln: layer normalisation in the critics' hidden layers (policy_kwargs critic_layer_norm, ours), a
#   stabiliser of critics without target networks, against evaluations that swing.
# None of the three was kept at 150 episodes (x LOS-PID, median 100-150; avg1e-4: 1.42, 1.29): thrust0.08 1.44, 1.21;
# cubic 1.87, 2.43; ln 1.43, 1.47. At 300 episodes (median 250-300) thrust0.08 1.04, 1.08 against avg1e-4-300's
# 1.13 (seed 0); its best policy, -179.4 (seed 0, episode 220), is RT1's MPQ-DPG agent without the precision
# term (trained_agents, experiment id 4).
# - avg1e-4-thrust0.08-utd2: two gradient steps per env step (gradient_steps 2) over thrust0.08, so 150 episodes
#   hold the updates of 300 (thrust0.08's median went from 1.44 and 1.21 at 100-150 to 1.04 and 1.08 at 250-300 on
#   the same ten-episode buffer), with actor_averaging halved to 5e-5 (one average step per gradient step): its time
#   constant stays ~10 episodes. Stopped at 90 episodes on seed 0 and 50 on seed 1, not learned: -47 463.3 at 90
#   (thrust0.08 -263.8) and -55 440.7 at 50 (thrust0.08 -433.8); twice the updates on the same ten episodes, without
#   target networks, held seed 0 between -16 868 and -47 463 from episode 40 on.
# - avg1e-4-gamma0.98: the discount at 0.98 instead of the paper's 0.99, a horizon of ~5 s instead of ~10 s. MPQ-DPG
#   bootstraps from its live critics (no target networks), and gamma is the contraction of that bootstrap: a
#   shorter horizon halves the scale of the values the critics must resolve a 0.2 m lag against.
# - avg1e-4-gamma0.95: the discount at 0.95 (a ~2 s horizon), whether a shorter one goes further.
# gamma0.98 on RT1: x LOS-PID (median 100-150) 1.27, 1.05, 1.12 against avg1e-4's 1.42, 1.29, 1.16; gamma0.95
# 1.10, 1.32, 1.20, learning later. Run on RT2: 13.45 (seed 0 tracked only from episode 130), 1.61 and 1.92 against
# 1.52, 1.34 and 3.59, so kept for RT1 only.
# - avg1e-4-gamma0.98-thrust0.08: the two levers that each moved the settled error, together. Not kept: 1.11 on
#   seed 0, and seed 1 had not learned by episode 150 (180.93; best -15 430.3 at 100).
# - avg1e-4-normal0.58: Gaussian exploration noise instead of the paper's OU, at the OU's stationary standard
#   deviation (0.32 / sqrt(2 * 0.15) = 0.58): the same spread of actions at a state, without OU's slow drift,
#   which keeps the vehicle off the path (the buffer holds few transitions near it).
# - avg3e-5-gamma0.98: gamma0.98's training to the bit, acting with an actor average of a ~33-episode time
#   constant instead of ~10 (gamma0.98's live actors 1.40, 1.24, 1.12 against its average's 1.27, 1.05, 1.12).
# Neither was kept: normal0.58 had not learned by episode 80 on either seed (best -23 059.5 and -16 405.2;
# avg1e-4 -212.5 and -231.4 at 80), stopped there; like ou0.16, it points to the OU's drift as what makes it learn early.
# avg3e-5-gamma0.98: 1.28, 1.03 against gamma0.98's 1.27, 1.05: the longer average lags (-359.7 and -224.2 at
# episode 100) and ends where the shorter one does.
# - avg1e-4-gamma0.98-batch256: minibatches of 256 instead of the paper's 64 over gamma0.98 (SB3's usual size):
#   gamma0.98's seed 2 still improves at episode 150, and a quarter of the gradient noise per step is a way to
#   more precise critics without more bootstraps (two gradient steps per env step did not learn). Not kept: 1.27,
#   1.17 against 1.27, 1.05, learning later (episodes 50 and 70), at 1.8x the wall time.
# - avg1e-4-nstep5: five-step returns (MPQDPG(n_steps=5), SB3's NStepReplayBuffer) over avg1e-4: a tenth of a second
#   per control period makes one step's bootstrap carry nearly the whole value, from critics without target networks;
#   five steps bootstrap half a second later, from the rewards actually earned in between. Not kept: seed 0 had not
#   learned by episode 150 (79.87; best -12 307.2), seed 1 1.28 against avg1e-4's 1.42, 1.29.
# - avg1e-4-ddpglike: SB3's DDPG's three stabilisers together over avg1e-4 (no critic L2, the actors' learning rate
#   at 1e-3, target networks with tau 0.005): each alone made MPQ-DPG learn later, and DDPG with all three settles
#   closer to the path (0.11 m against 0.20 m). Not kept: 1.35, 1.15 (DDPG's seeds 0 and 1: 1.33, 1.11), tracking
#   from episodes 50 and 60: with DDPG's stabilisers MPQ-DPG reads as DDPG does, no closer.
# - avg1e-4-repeat2: each action held for two control periods (the env's action_repeat=2, ours), so a decision's effect
#   on the value is twice one period's (Tallec et al. 2019: critics resolve an action's effect least well at small time
#   steps); the discount at 0.98 per decision and actor_averaging at 2e-4 keep avg1e-4's horizon in seconds and its
#   average's time constant in episodes. Not kept: 65.34 and 205.79, not learned within the budget (seed 0 came below
#   -1 000 only at episode 150, -690.0; seed 1 -34 017.5 at best), with half the gradient steps of an episode.
# - avg1e-4-gamma0.98-300: gamma0.98 to 300 episodes (the stretch goal's budget) on its two closest seeds; its first
#   150 episodes are gamma0.98's run. Medians (x LOS-PID) over 150-200, 200-250, 250-300: seed 1 1.00 (-186.2),
#   1.16, 1.09; seed 2 1.11, 1.05, 1.17: at LOS-PID's level, not past it, and not held.
# - avg1e-4-gamma0.98-ddpglike: the discount and DDPG's stabilisers together, RT1's two closest levers at 150 episodes.
#   RT1 1.14, 1.07, 1.07 (tracking from episodes 40, 60, 40): the closest three seeds yet, each ahead of DDPG's 1.33,
#   1.11, 1.12, none past LOS-PID. RT2 seed 1 2.06 (avg1e-4 1.34): held at one constant policy from episode 20 to 70
#   (-2 707 629.3 at every evaluation of 20-50), tracking only from 120; seeds 0 and 2 1.39, 1.46 (avg1e-4 1.52, 3.59).
# - avg1e-4-gamma0.98-ddpglike-thrust0.08: the thrust's noise at a quarter over that pair. 1.16, 1.05: the pair's level.
# - avg1e-4-gamma0.98-ddpglike-fine0.5: the error now a second time over 0.5 m (the env's fine_scale) over that pair:
#   ten times the resolution near the path, where the pair still lags. fine0.5 over the paper's hyper-parameters
#   (1.51 against mpqdpg-n2's 1.91 on seed 0) stopped seed 1 from learning; the pair learns more steadily. Not kept:
#   seed 0 held one constant policy from episode 30 (-728 966.7 at every evaluation of 40-60; the pair -588.7 at 40,
#   -246.1 at 50), stopped at 62.
# - avg5e-5-gamma0.98-ddpglike-utd2: two gradient steps per env step over that pair, the actors' average at half the
#   rate (the same ~10-episode time constant): 150 episodes with the updates of 300. Without target networks two
#   steps held thrust0.08-utd2 off the path; the pair bootstraps from target networks. Not kept: 1.09, 1.04 (the pair
#   1.14, 1.07), learning earlier (-463.7 at episode 20 on seed 0) at 1.8x the wall time an episode.
# - avg1e-4-gamma0.98-ddpglike-precision0.5: the env's precision_scale=0.5 (ours) over that pair, the training reward's
#   bounded precision term -(1 - exp(-|e| / 0.5 m)). The pair's best policies sit off the path by a steady offset
#   after 20 s (seed 0 0.12-0.25 m across the track, seed 1 up to 0.21 m ahead): 0.01-0.06 a step in eq. (15)'s e'e,
#   whose slope at the path is nil; the term charges 0.21-0.39 a step for it.
# - avg1e-4-gamma0.98-ddpglike-precision0.5-ig: the same with the actors' outputs bounded by inverting gradients
#   (MPQDPG(action_bounding="inverting-gradients"), ours) instead of tanh, on the seed whose tanh actors saturated.
# - avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3: the same with MPQDPG(preactivation_penalty=1e-3) (ours), a pull on
#   the actors' pre-tanh outputs that keeps the tanh output, on the seed whose tanh actors saturated (seed 1, pre-tanh
#   values 21-31 on average, |dQ/da| 0.2-0.3) and on a seed that tracked (seed 0: rudder pre-tanh 2.2 on average).
#   RT1 0.96 (seed 0, -178.8), 0.96 (seed 1, -179.9, tracking from episode 30): the goal on both, seed 1 included.
# - avg1e-4-gamma0.98-ddpglike-precision0.5-mirror: the same with every replayed transition mirrored with probability
#   0.5 (mirror_probability, ours: the task's port-starboard symmetry, RemusTrackingEnv.mirror_signs), on RT2, where
#   precision0.5's seed 0 tracks the sine's two turns unequally (eq. 15's cost per 10 s after the turns to port 43,
#   to starboard 66; LOS-PID 37 and 37). RT2 1.19 (seed 0), 0.99 (seed 1, the goal; -524.5 at 140): seed 1's best
#   policy costs 11.8, 15.1, 11.8 per 10 s after the turns (LOS-PID 37.0, 36.6, 37.0; precision0.5's seed 1 52.7,
#   43.8, 52.9).
# - avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror: both levers, the configuration both trajectories would share.
#   RT2 1.15 (seed 0, -620.0 at 140), 1.03 (seed 1, -593.5 at 140), both still improving at 150; RT1 0.97, 1.00, 1.09
#   (pre1e-3 alone 0.96, 0.96, 0.95): the mirror costs RT1's one-way spiral precision, so RT1's chosen configuration
#   is pre1e-3 (zoo_configs/mpqdpg_tracking.yml).
# Two levers over that on RT2, where seed 0's best policy spends 360 of its 535 of eq. (15)'s tracking cost in the first
# 10 s (LOS-PID 470 of 649) and its evaluations still improve at episode 150:
# - ...-pre1e-3-mirror-cost0.1: cost_scale 0.1, a log that stays near-linear up to ~10 a step, so the approach from a
#   metres-off start weighs in training as it does in eq. (15); the precision term keeps the slope at the path.
# - avg5e-5-...-pre1e-3-mirror-utd2: two gradient steps per env step, the actors' average at half the rate (the same
#   ~10-episode time constant in episodes): 150 episodes with the updates of 300, at 1.8x the wall time.
# cost0.1: seed 0 0.98 (-657.2; -454.0 at 150, past NMPC's -493.2; first 10 s 310), seed 1 1.49 (-997.1), tracking
#   only from episode 80 (-1 990.6; the pair -1 137.0 there), seed 2 not learned by episode 50 (-171 499.1), stopped at 58.
# utd2: seed 0 0.83 (-553.8; -440.7 at 150, past NMPC; -697.4 at 70, the pair -924.9), seed 1 0.86 (-574.4; -506.5 at
#   130; tracking from episode 20), seed 2 0.70 (-471.2, past NMPC's mean: the stretch goal's median; -401.9 at 140):
#   the goal on every seed, so RT2's chosen configuration (zoo_configs/mpqdpg_tracking.yml).
# - avg5e-5-...-pre1e-3-utd2 on RT1 (no mirror: it costs RT1 precision), for the stretch goal: 1.00 (seed 0, -186.6;
#   best -177.7 at 90), against the chosen one-update configuration's 0.96, 0.96, 0.95: not kept.
# precision0.5 on RT1: 0.91 (seed 0, -170.1) and 0.98 (seed 2, -182.8), the goal on both; seed 1 held one constant
#   policy from episode 30 (-581 692.2 at 40-100, both tanh actors saturated), stopped at 100. RT2 seed 0 1.23 (the pair
#   1.39). precision0.5-ig: 1.20 (seed 0), 1.10 (seed 1, tracking from 60): learns where tanh saturated, loses the
#   precision where it did not; not kept.
# Beside the from-scratch runs, warm starts (the issue's allowance, never the headline):
# - avg1e-4-residual0.25: the env's residual on LOS-PID (ours): the vehicle gets LOS-PID's action plus a quarter of the
#   policy's (a zero action is LOS-PID to the bit). 1.02, 1.56: the first updates, through critics that have not
#   learned, move it off LOS-PID (-293.7 and -331.8 at episode 10) and seed 1 does not come back.
# - avg1e-4-residual0.25-warmup: the same with the actors held for the first 20 000 steps (critic_warmup) while the
#   critics learn LOS-PID's values: -186.7 and -186.6 up to episode 20 (LOS-PID), then 1.02, 1.08 on RT1: at
#   LOS-PID's level, single evaluations past it (-176.7 at 70, seed 1), none held. RT2 1.09, 1.10: worse than
#   LOS-PID at every evaluation after the actors move (-676.0 to -877.0; LOS-PID -668.5).
# The comparison under the same formulation (env options), RT1 and RT2, three seeds each:
# - td3, ddpg: SB3's own TD3 and DDPG as they are (zoo_configs/td3.yml, ddpg.yml: the paper's networks,
#   noise, buffer and batch, SB3's learning rate 1e-3 for actor and critic, target networks).
# - mpqdpg-n4-avg1e-4: n = m = 4; mpqdpg-n2-random-avg1e-4: the critic chosen at random, not by EABE
#   (the paper's ablation).
# - td3-precision0.5, ddpg-precision0.5: the same two on the chosen configuration's env options (precision_scale 0.5),
#   RT1 and RT2. RT1: DDPG 1.00, 1.12, 1.06 (best -175.0 at 120, seed 2; each seed back to -235.9..-327.0 within 20
#   episodes of its best); TD3 1.13, 1.49, 1.08 (best -190.4 at 70, seed 0: no evaluation past LOS-PID's mean);
#   MPQ-DPG's chosen 0.96, 0.96, 0.95. RT2: DDPG 2.04, 1.31, 0.86 (best -416.3 at 130, seed 2); TD3 1.90, 2.60, 1.26
#   (best -569.6); MPQ-DPG's utd2 0.83, 0.86, 0.70.
# n4 on RT2 tracked on seed 2 only, from episode 120 (4.51 x LOS-PID over 100-150); seeds 0 and 1 not by 150.
# random on RT2: seed 0 not learned by 90 (stopped); seeds 1 and 2 1.58 and 1.55, as close as EABE's 1.52, 1.34, 3.59.
# - mpqdpg-n4-...-pre1e-3, mpqdpg-n2-random-...-pre1e-3: n = 4 and the random critic under RT1's chosen configuration.
#   n4 1.22, 1.01, 1.00; random 0.95, 0.91, 0.95 (EABE 0.96, 0.96, 0.95): the ablation holds the goal too.
# - mpqdpg-n2-random-avg1e-4-gamma0.98, mpqdpg-n2-random-avg1e-4-ddpglike: which lever makes the random critic as good
#   as EABE, one at a time over random-avg1e-4 (235, 261: not tracking by 150). The discount: 1.28, 1.11 (EABE's
#   gamma0.98 1.27, 1.05); DDPG's stabilisers: 1.36, 1.67 (EABE's ddpglike 1.35, 1.15).
# - mpqdpg-n2-random-...-pre1e-3-mirror-utd2: the random critic under RT2's chosen configuration: 1.22 (seed 0, -523.2
#   at 150, its best), 0.70 (-466.3), 0.73 (-490.6), both past NMPC's mean (EABE 0.83, 0.86, 0.70).
# - mpqdpg-n2-...-precision0.25-pre1e-3: RT1's chosen configuration with the precision term's scale at 0.25 m, for
#   the RT1 stretch: 0.93, 0.96 against 0.5's 0.96, 0.96; carried on to 300 (resumed at 150): 0.92, 0.94, 0.95 and
#   0.93, 0.93, 0.93 over 150-200, 200-250, 250-300 (best -169.2, -168.2): level from 150 on, 1.12x NMPC's mean.
# - mpqdpg-n2-...-pre1e-3-knee10: the log's knee at c = 10 instead of 1 (cost_scale 0.1, precision_weight 0.1,
#   reward_scale 10: -10 log(1 + c / 10) and the precision term), for RT1's approach from the start, where two thirds
#   of NMPC's lead lie (docs/results/tracking.md, the RT1 stretch): 4.77, 1.25, later to learn (episodes 80, 50).
# - mpqdpg-n2-...-pre1e-3-buffer100k: RT1's chosen configuration with a replay buffer of 100 episodes (the paper's
#   10), for the RT1 stretch: 11.07 on seed 0 (above -1 000 up to episode 130; -469.5 at 150): much later to learn,
#   as buffer100k was under the paper's settings. Seed 1 not run.
# - mpqdpg-n2-...-pre1e-3-lin: the same with both learning rates brought down linearly to 0 over the run (lin_1e-3,
#   rl_zoo3's schedule), for the stretch's optimisation: 1.09 on seed 0 (best -192.4 at 130): it learned sooner
#   (-225.8 at 70) and levelled off short of LOS-PID's mean as the rates fell.
# - mpqdpg-n2-...-pre1e-3-lin300: the same over 300 episodes (the rates at half their start at 150): 1.06, 0.92, 0.91,
#   0.97 (seed 0) and 0.92, 0.93, 0.97, 0.98 (seed 1) over 100-150, 150-200, 200-250, 250-300; best -168.6, -166.2;
#   back to -175.0..-186.9 over 250-300 as the rates near 0. No closer to NMPC than precision0.25's plateau.
# - mpqdpg-n2-...-pre1e-3-critic800: the chosen configuration with critics of 800-600 (the actors 400-300), at 1.9x
#   the wall time: 1.03, 0.93 (best -183.5 at 120, -168.4 at 140); no closer to NMPC. Not kept.
# - mpqdpg-n2-...-precision0.5-pre3e-4: the pre-tanh penalty at a third of the chosen weight: 0.94, 1.04 (best -172.5
#   at 130, -177.1 at 140); seed 1, whose actors saturated without the penalty, learns. Not kept.
# - mpqdpg-n4-...-pre1e-3-mirror-utd2: n = 4 under RT2's chosen configuration: 0.96 (best -602.0 at 120), 1.23 (still
#   improving: -701.2 at 150), 1.64; behind n = 2 on every seed, as on RT1.
# - ddpg-gamma0.98-precision0.5: DDPG with the discount of MPQ-DPG's chosen configuration, for a comparison of
#   equally screened algorithms: 1.06, 1.15, 1.04 (at 0.99: 1.00, 1.12, 1.06); seed 2's -165.8 at 140 is the best
#   single RT1 evaluation of any run, -186.9 at 150.
# - ddpg-precision0.5-mirror-utd2: DDPG on RT2 with RT2's two data-side levers (the mirror, two updates a step), for a
#   comparison of equally screened algorithms on RT2: 1.13 (seed 0; -78 004.0 at 130), 0.73 (seed 1, past NMPC's mean;
#   -433.2 at 150); seed 2 1.03 (-511.5 at 130, its best). MPQ-DPG's utd2 0.83, 0.86, 0.70.
# The generalist, mpqdpg-n2-avg1e-4-general: avg1e-4 trained on RemusTracking-Random-v0 (a new reference
# at every reset: circles, spirals, sines, lines; docs/environment.md), evaluated on random references
# (eval.csv) and on RT1 and RT2, which it never trains on (eval_RT1.csv, eval_RT2.csv).
#   RT1 2.13, 1.57; RT2 1.99, 1.59 (x LOS-PID over 100-150): it runs wide where RT1's radius falls below 8 m, the
#   tightest of its references, and at RT2's crests (4.05 m).
# - avg1e-4-general-radius6.5: the same on references down to 6.5 m (the env's random_min_radius, ours): seed 0 not
#   learned by 150, seed 1 2.19, 2.12. Not kept.
# - ...-pre1e-3-general: RT1's chosen configuration on the random references, one seed: 2.02, 4.30 (best -268.7 and
#   -807.5 at 140); ...-pre1e-3-general-radius6.5 the same down to 6.5 m: 2.26, 6.42 at 100-150 (best -251.6 and
#   -793.1 at 150, still improving), carried on to 300 episodes (resumed at 150): 1.14, 1.19 over 250-300 (best -189.0 at 250, -611.1 at 270), not
#   published: its best on the random references (episode 300) is -3 765.0 on RT2. Its RT2 losses are at the starts
#   more than 45 deg off the sine's direction (RT2's paper starts reach 77.5 deg; the random references' pi/4): those
#   seven average -10 161.6 (LOS-PID -1 347.9), the other thirteen -319.9 (LOS-PID -302.6).
# - ...-general-radius6.5-curvature: the same with the circles' and spirals' radii curvature-uniform (the env's
#   random_radius_law, ours: 25 % of the circles below 8 m, against 8 %): 1.82, 1.26 at 100-150, 1.08, 1.12 at
#   250-300 (best -189.4 at 250, -677.7 at 290), random references -171.6: the closest generalist, one seed.
#   Published as trained_agents/mpqdpg/RemusTracking-Random-v0_2 (episode 130, its best on the random references).
#   Seed 1: 33.77, 2.49 at 100-150 (RT1 lost the path on some starts over episodes 120-160), 1.11, 3.11 at 250-300
#   (RT2 swings: -3 336.5 at 280); the closeness of seed 0 does not carry over to a second seed.
# - ...-curvature-heading90: the same with starts within 90 deg of the reference's direction (random_start_heading,
#   ours), to cover RT2's: 1.80, 1.29 at 100-150, 1.28, 1.27 at 250-300; RT2 still swings (-7 645.2 at 230, one
#   start at 59.6 deg costs -123 644 at 250). Not kept.
# - ...-curvature-mirror: the curvature-uniform run with each replayed transition mirrored with probability 0.5
#   (mirror_probability, RT2's lever: references turn both ways), over 450 episodes (seed 0: 300, then carried on).
#   Seed 1 holds the goal over 400-450: RT1 -186.4 (LOS-PID -186.5), RT2 -549.5 (0.82x; -474.9 at 300, past NMPC);
#   seed 2 1.05, 0.95 there (1.08, 1.33 over 250-300); seed 0 1.08, 1.44 (1.18, 1.03 over 250-300). RT2 closer than without the
#   mirror on each seed over 250-300: the zoo config's random references' block (zoo_configs/mpqdpg_tracking.yml).
#   Seeds 3 and 4: 1.09, 0.95 and 0.97, 0.79 over 400-450 (seed 4 holds the goal too: two seeds of five on both, four on
#   RT2). Seed 4's final policy, the best last evaluation on the random references (-160.4), is published as
#   trained_agents/mpqdpg/RemusTracking-Random-v0_3 (export --model final): RT1 -181.0, RT2 -531.1.
name: tracking
episodes: 150
seeds: [0, 1]
trajectories: [RT1]
checkpoint_every: 10
eval_every: 10
eval_episodes: 20
eval_seed: 0
env_kwargs: {observation: tracking, reward: log}
variants:
  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml}
  mpqdpg-n2-cost10: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, env_kwargs: {cost_scale: 10}}
  mpqdpg-n2-buffer100k: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {buffer_size: 100000}}
  mpqdpg-n2-fine0.5: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, env_kwargs: {fine_scale: 0.5}}
  mpqdpg-n2-integral10: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, env_kwargs: {integral_time: 10.0}}
  mpqdpg-n2-ou0.16: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {noise_std: 0.16}}
  mpqdpg-n2-avg1e-4:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-fine0.5-avg1e-4:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, env_kwargs: {fine_scale: 0.5}}
  mpqdpg-n2-avg1e-4-l2e-3:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, critic_weight_decay: 0.001}}
  mpqdpg-n2-avg1e-4-ou0.16:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, noise_std: 0.16}}
  mpqdpg-n2-avg1e-4-anneal:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, noise_anneal: {start: 50000, end: 100000, final_scale: 0.25}}}
  mpqdpg-n2-avg1e-4-actor1e-3:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, actor_learning_rate: 0.001}}
  mpqdpg-n2-avg1e-4-target0.005:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, target_tau: 0.005}}
  mpqdpg-n2-avg1e-4-thrust0.08:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, noise_std: [0.08, 0.32]}, episodes: 300, trajectories: [RT1, RT2]}
  mpqdpg-n2-avg1e-4-thrust0.08-utd2:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.00005, noise_std: [0.08, 0.32], gradient_steps: 2}}
  mpqdpg-n2-avg1e-4-300:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, episodes: 300}
  mpqdpg-n2-avg1e-4-cubic:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, env_kwargs: {thrust_map: cubic}}
  mpqdpg-n2-avg1e-4-ln:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, policy_kwargs: "dict(net_arch=[400, 300], critic_layer_norm=True)"}}
  mpqdpg-n2-avg1e-4-gamma0.98:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-avg1e-4-gamma0.98-thrust0.08:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, noise_std: [0.08, 0.32]}}
  mpqdpg-n2-avg1e-4-gamma0.95:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.95}, seeds: [0, 1, 2]}
  mpqdpg-n2-avg1e-4-normal0.58:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, noise_type: normal, noise_std: 0.58}}
  mpqdpg-n2-avg3e-5-gamma0.98:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.00003, gamma: 0.98}}
  mpqdpg-n2-avg1e-4-gamma0.98-batch256:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, batch_size: 256}}
  mpqdpg-n2-avg1e-4-nstep5:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, n_steps: 5}}
  mpqdpg-n2-avg1e-4-gamma0.98-300:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98}, episodes: 300, seeds: [1, 2]}
  mpqdpg-n2-avg1e-4-ddpglike:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005}}
  mpqdpg-n2-avg1e-4-repeat2:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0002, gamma: 0.98}, env_kwargs: {action_repeat: 2}}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-thrust0.08:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, noise_std: [0.08, 0.32]}}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-fine0.5:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005}, env_kwargs: {fine_scale: 0.5}}
  mpqdpg-n2-avg5e-5-gamma0.98-ddpglike-utd2:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.00005, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, gradient_steps: 2}}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-ig:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, action_bounding: inverting-gradients}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1, 2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.25-pre1e-3:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.25}, seeds: [0, 1, 2], episodes: 300}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-buffer100k:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, buffer_size: 100000}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-lin:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: lin_1e-3, learning_rate: lin_1e-3, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-lin300:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: lin_1e-3, learning_rate: lin_1e-3, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1], episodes: 300}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-critic800:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, policy_kwargs: "dict(net_arch=dict(pi=[400, 300], qf=[800, 600]))"}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre3e-4:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.0003}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-knee10:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5, precision_weight: 0.1, cost_scale: 0.1}, reward_scale: 10, seeds: [0, 1]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, mirror_probability: 0.5}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror-cost0.1:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, mirror_probability: 0.5}, env_kwargs: {precision_scale: 0.5, cost_scale: 0.1}, trajectories: [RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-avg5e-5-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror-utd2:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.00005, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, mirror_probability: 0.5, gradient_steps: 2}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-avg5e-5-gamma0.98-ddpglike-precision0.5-pre1e-3-utd2:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.00005, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, gradient_steps: 2}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT1], seeds: [0]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-mirror:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, mirror_probability: 0.5}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT2], seeds: [0, 1]}
  mpqdpg-n2-avg1e-4-residual0.25:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, env_kwargs: {residual: los-pid, residual_scale: 0.25}}
  mpqdpg-n2-avg1e-4-residual0.25-warmup:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, env_kwargs: {residual: los-pid, residual_scale: 0.25}, critic_warmup: 20000, trajectories: [RT1, RT2]}
  td3: {algo: td3, conf: zoo_configs/td3.yml, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  ddpg: {algo: ddpg, conf: zoo_configs/ddpg.yml, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  td3-precision0.5:
    {algo: td3, conf: zoo_configs/td3.yml, env_kwargs: {precision_scale: 0.5}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  ddpg-precision0.5:
    {algo: ddpg, conf: zoo_configs/ddpg.yml, env_kwargs: {precision_scale: 0.5}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  ddpg-gamma0.98-precision0.5:
    {algo: ddpg, conf: zoo_configs/ddpg.yml, hyperparams: {gamma: 0.98}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1, 2]}
  ddpg-precision0.5-mirror-utd2:
    {algo: ddpg, conf: zoo_configs/ddpg.yml, hyperparams: {mirror_probability: 0.5, gradient_steps: 2}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT2], seeds: [0, 1, 2]}
  mpqdpg-n4-avg1e-4:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4, actor_averaging: 0.0001}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-random-avg1e-4:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {critic_selection: random, actor_averaging: 0.0001}, trajectories: [RT1, RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-random-avg1e-4-gamma0.98:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {critic_selection: random, actor_averaging: 0.0001, gamma: 0.98}}
  mpqdpg-n2-random-avg1e-4-ddpglike:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {critic_selection: random, actor_averaging: 0.0001, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005}}
  mpqdpg-n4-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4, actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1, 2]}
  mpqdpg-n2-random-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {critic_selection: random, actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5}, seeds: [0, 1, 2]}
  mpqdpg-n2-random-avg5e-5-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror-utd2:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {critic_selection: random, actor_averaging: 0.00005, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, mirror_probability: 0.5, gradient_steps: 2}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT2], seeds: [0, 1, 2]}
  mpqdpg-n4-avg5e-5-gamma0.98-ddpglike-precision0.5-pre1e-3-mirror-utd2:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {n_actors: 4, n_critics: 4, actor_averaging: 0.00005, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, mirror_probability: 0.5, gradient_steps: 2}, env_kwargs: {precision_scale: 0.5}, trajectories: [RT2], seeds: [0, 1, 2]}
  mpqdpg-n2-avg1e-4-general:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, trajectories: [Random], seeds: [0, 1], eval_trajectories: [RT1, RT2]}
  mpqdpg-n2-avg1e-4-general-radius6.5:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001}, env_kwargs: {random_min_radius: 6.5}, trajectories: [Random], seeds: [0, 1], eval_trajectories: [RT1, RT2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-general:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5}, trajectories: [Random], seeds: [0], eval_trajectories: [RT1, RT2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-general-radius6.5:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5, random_min_radius: 6.5}, trajectories: [Random], seeds: [0], episodes: 300, eval_trajectories: [RT1, RT2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-general-radius6.5-curvature:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5, random_min_radius: 6.5, random_radius_law: curvature}, trajectories: [Random], seeds: [0, 1], episodes: 300, eval_trajectories: [RT1, RT2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-general-radius6.5-curvature-mirror:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001, mirror_probability: 0.5}, env_kwargs: {precision_scale: 0.5, random_min_radius: 6.5, random_radius_law: curvature}, trajectories: [Random], seeds: [0, 1, 2, 3, 4], episodes: 450, eval_trajectories: [RT1, RT2]}
  mpqdpg-n2-avg1e-4-gamma0.98-ddpglike-precision0.5-pre1e-3-general-radius6.5-curvature-heading90:
    {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {actor_averaging: 0.0001, gamma: 0.98, critic_weight_decay: 0.0, actor_learning_rate: 0.001, target_tau: 0.005, preactivation_penalty: 0.001}, env_kwargs: {precision_scale: 0.5, random_min_radius: 6.5, random_radius_law: curvature, random_start_heading: 1.5707963267948966}, trajectories: [Random], seeds: [0], episodes: 300, eval_trajectories: [RT1, RT2]}
