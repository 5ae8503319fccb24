spec: tracking
variant: td3
algo: td3
conf: td3.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT2
seed: 1
episode: 80
timesteps: 80000
eval_reward: -585.7546211727273
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -311.491
  rms_error: 0.532
  max_error: 1.59
