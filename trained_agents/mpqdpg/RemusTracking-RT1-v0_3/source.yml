spec: tracking
variant: mpqdpg-n2-avg1e-4
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  actor_averaging: 0.0001
reward_scale: 1.0
trajectory: RT1
seed: 2
episode: 130
timesteps: 130000
eval_reward: -203.19216857888662
eval_episodes: 20
run_episodes_so_far: 150
fixed_start_replay:
  total_reward: -509.047
  rms_error: 0.604
  max_error: 3.449
