spec: tracking
variant: ddpg
algo: ddpg
conf: ddpg.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT2
seed: 1
episode: 130
timesteps: 130000
eval_reward: -528.9393683486394
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -216.162
  rms_error: 0.443
  max_error: 1.555
