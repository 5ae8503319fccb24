spec: learns_better
variant: mpqdpg-n2-inverting-gradients
algo: mpqdpg
conf: mpqdpg.yml
hyperparams:
  action_bounding: inverting-gradients
reward_scale: 1.0
trajectory: RT1
seed: 0
episode: 990
timesteps: 990000
eval_reward: -7853.169990918829
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -8550.047
  rms_error: 2.885
  max_error: 4.934
