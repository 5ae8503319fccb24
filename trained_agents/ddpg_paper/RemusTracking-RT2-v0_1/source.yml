spec: publish
variant: ddpg
algo: ddpg_paper
conf: ddpg_paper.yml
hyperparams: {}
reward_scale: 1.0
trajectory: RT2
seed: 0
episode: 770
timesteps: 770000
eval_reward: -8964.319029092514
eval_episodes: 3
run_episodes_so_far: 1000
fixed_start_replay:
  total_reward: -9840.448
  rms_error: 3.035
  max_error: 6.852
