"""The repository stays light: no checkpoint, replay buffer or random state is tracked by git."""

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MAX_TRACKED_BYTES = 5 * 1024 * 1024


def _tracked_files() -> list[Path]:
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / name for name in out.decode().split("\0") if name]


def test_no_tracked_file_is_larger_than_5_mb():
    tracked = _tracked_files()
    assert tracked, "git ls-files listed nothing"
    too_big = [
        f"{p.relative_to(ROOT)} ({p.stat().st_size / 2**20:.1f} MiB)"
        for p in tracked
        if p.is_file() and p.stat().st_size > MAX_TRACKED_BYTES
    ]
    assert not too_big, f"tracked files over 5 MiB (keep checkpoints out of git): {too_big}"


def test_no_model_replay_buffer_or_random_state_is_tracked_under_experiments_results():
    names = [p.relative_to(ROOT).as_posix() for p in _tracked_files()]
    results = [n for n in names if n.startswith("experiments/results/")]
    assert any(n.endswith("episodes.csv") for n in results), "the runs' CSVs are what git keeps"
    # models, snapshots and checkpoints are .zip, replay buffers and random states .pkl (the folder's .gitignore)
    forbidden = [n for n in results if n.endswith((".zip", ".pkl"))]
    assert not forbidden, f"run state tracked by git: {forbidden}"
