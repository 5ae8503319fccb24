spec: publish
variant: mpqdpg-n2
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  n_actors: 2
  n_critics: 2
reward_scale: 1.0
trajectory: RT2
seed: 3
episode: 1340
timesteps: 1340000
eval_reward: -13485.613482675302
eval_episodes: 3
run_episodes_so_far: 1500
fixed_start_replay:
  total_reward: -16225.618
  rms_error: 3.813
  max_error: 8.654
