spec: tracking
variant: mpqdpg-n2-avg1e-4
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  actor_averaging: 0.0001
reward_scale: 1.0
trajectory: RT2
seed: 1
episode: 60
timesteps: 60000
eval_reward: -809.5437022978181
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -466.104
  rms_error: 0.67
  max_error: 1.562
