import torch

# Two pytest-xdist workers on two cores: one torch thread each.
torch.set_num_threads(1)
