spec: publish
variant: ddpg
algo: ddpg_paper
conf: ddpg_paper.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT1
seed: 1
episode: 940
timesteps: 940000
eval_reward: -1855.1804005757956
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -2116.678
  rms_error: 1.283
  max_error: 3.431
