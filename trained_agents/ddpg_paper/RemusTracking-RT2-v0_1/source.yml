spec: publish
variant: ddpg
algo: ddpg_paper
conf: ddpg_paper.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT2
seed: 1
episode: 910
timesteps: 910000
eval_reward: -5981.54332252092
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -5731.024
  rms_error: 2.235
  max_error: 4.799
