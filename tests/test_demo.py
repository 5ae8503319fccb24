"""The main job runs, writes its outputs, and resumes from its last checkpoint."""

from sb3_mpqdpg import MPQDPG
from sb3_mpqdpg.demo import main


def test_demo_trains_evaluates_and_resumes(tmp_path):
    summary = main(["--timesteps", "300", "--out", str(tmp_path), "--checkpoint-freq", "100"])
    assert set(summary) == {"total_reward", "rms_error", "max_error"} and summary["total_reward"] < 0
    assert (tmp_path / "demo_RT1.png").stat().st_size > 10_000
    assert list((tmp_path / "tensorboard").rglob("events.out.tfevents.*"))
    assert sorted(p.name for p in (tmp_path / "checkpoints").glob("mpqdpg_*_steps.zip"))[-1] == "mpqdpg_300_steps.zip"
    main(["--timesteps", "450", "--out", str(tmp_path), "--checkpoint-freq", "100", "--resume"])
    assert MPQDPG.load(tmp_path / "mpqdpg_RT1.zip").num_timesteps == 450
