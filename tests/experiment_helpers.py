"""What the experiment tests share: a tiny spec, its CSV rows, a clone of a run folder."""

import csv
from pathlib import Path


REPO = Path(__file__).resolve().parents[1]
SMALL = "{policy_kwargs: {net_arch: [8, 8]}, learning_starts: 30}"


def write_spec(tmp_path, name="tiny", episodes=3, seeds="[0, 1]", extra_variant=True, checkpoint_every=1, steps=50):
    text = f"""name: {name}
episodes: {episodes}
seeds: {seeds}
trajectories: [RT1]
baseline: ddpg
checkpoint_every: {checkpoint_every}
eval_every: 2
eval_episodes: 1
env_kwargs: {{episode_steps: {steps}}}
variants:
  ddpg: {{algo: ddpg_paper, conf: zoo_configs/ddpg_paper.yml, hyperparams: {SMALL}}}
"""
    if extra_variant:
        text += (
            "  mpqdpg-n2: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml,"
            " hyperparams: {n_actors: 2, n_critics: 2, policy_kwargs: {net_arch: [8, 8]}, learning_starts: 30}}\n"
        )
    path = tmp_path / f"{name}.yml"
    path.write_text(text)
    return path


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def rows_but_wall_time(path):
    """A run's CSV rows without their wall time: what an interrupted run and an uninterrupted one share."""
    return [{k: v for k, v in row.items() if k != "wall_time"} for row in read_rows(path)]


def _clone_without_models(folder):
    """What a clone of a results folder has of a run: its rows and state.json, not the large files."""
    for name in ("model.zip", "replay_buffer.pkl", "random_state.pkl"):
        (folder / "checkpoint" / name).unlink()
    for path in [folder / "best_model.zip", folder / "model.zip", *(folder / "snapshots").glob("*.zip")]:
        path.unlink(missing_ok=True)


def write_training_totals(spec, out, rewards):
    """Each run's episodes.csv with ``rewards[(variant, seed)]`` as its totals, and a done.json."""
    for cfg in spec.runs():
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        r = rewards[(cfg.variant, cfg.seed)]
        (folder / "episodes.csv").write_text("episode,timesteps,total_reward,rms_error,wall_time\n"
                                             + "".join(f"{i + 1},{50 * (i + 1)},{x},1,{i}\n" for i, x in enumerate(r)))  # fmt: skip
        (folder / "done.json").write_text("{}")
