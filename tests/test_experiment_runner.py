"""The runner: runs on Ray and serially, checkpoints, resume after a kill or a crash, locks, time limits, rebuilds."""

import csv
import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from sb3_mpqdpg.experiments import load_spec, report, run_spec, table_rows
from sb3_mpqdpg.experiments.tables import runs_table
from sb3_mpqdpg.experiments.folders import episodes_written

from experiment_helpers import REPO, SMALL, _clone_without_models, read_rows, rows_but_wall_time, write_spec


def test_tiny_spec_runs_through_ray(tmp_path):
    import ray

    spec = load_spec(write_spec(tmp_path))
    out = tmp_path / "out"
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        results = run_spec(spec, out)
    finally:
        ray.shutdown()
    assert len(results) == 4 and all(r["episodes"] == 3 for r in results)
    assert episodes_written(spec.runs(), out) == 12  # what the progress display counts
    for cfg in spec.runs():
        folder = cfg.folder(out)
        rows = read_rows(folder / "episodes.csv")
        assert [int(r["episode"]) for r in rows] == [1, 2, 3]
        assert [int(r["timesteps"]) for r in rows] == [50, 100, 150]
        assert [int(r["episode"]) for r in read_rows(folder / "eval.csv")] == [2, 3]
        assert (folder / "model.zip").exists() and list((folder / "tensorboard").rglob("events.out.tfevents.*"))
        assert (folder / "model.zip").read_bytes() == (folder / "checkpoint" / "model.zip").read_bytes()  # the final model
        conf = {"ddpg": "zoo_configs/ddpg_paper.yml", "mpqdpg-n2": "zoo_configs/mpqdpg.yml"}[cfg.variant]
        for recorded in (
            json.loads((folder / "config.json").read_text()),
            json.loads((folder / "done.json").read_text())["run"],
        ):
            assert recorded["conf"] == conf  # the same in every clone
    text = report(spec, out)
    assert "| ddpg | 2 | 3 |" in text and "| mpqdpg-n2 | 2 | 3 |" in text and "Missing" not in text
    assert (out / "figures" / "fig6_performance_RT1.png").exists()
    # a second run skips the finished runs
    assert len(run_spec(spec, out, executor="serial")) == 4


def test_the_serial_progress_display_counts_episodes_written(tmp_path, capsys):
    spec = load_spec(write_spec(tmp_path, name="shown", episodes=2, seeds="[0]"))
    run_spec(spec, tmp_path / "out", executor="serial")
    err = capsys.readouterr().err
    assert "episodes=0/4, running=RT1/ddpg/seed_0" in err and "episodes=2/4, running=RT1/mpqdpg-n2/seed_0" in err
    assert "episodes=4/4, running=none" in err and "2/2" in err  # runs done / in the spec
    assert "episodes=4/4, running=RT1" not in err  # a run that has ended is not shown as running


def test_a_killed_run_resumes_from_its_checkpoint(tmp_path):
    spec_path = write_spec(tmp_path, name="killme", episodes=8, seeds="[0]", extra_variant=False, checkpoint_every=2, steps=60)
    out = tmp_path / "out"
    spec = load_spec(spec_path)
    (cfg,) = spec.runs()
    folder = cfg.folder(out)
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-m", "sb3_mpqdpg.experiments", "run", str(spec_path), "--out", str(out),
                             "--executor", "serial"], cwd=REPO, env=env, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    state_file = folder / "checkpoint" / "state.json"
    deadline = time.time() + 240
    while time.time() < deadline:
        if state_file.exists() and json.loads(state_file.read_text())["episodes"] >= 4:
            break
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (folder / "done.json").exists()
    checkpointed = json.loads(state_file.read_text())["episodes"]
    assert 4 <= checkpointed < 8
    before = read_rows(folder / "episodes.csv")[:checkpointed]

    (result,) = run_spec(spec, out, executor="serial")
    rows = read_rows(folder / "episodes.csv")
    assert [int(r["episode"]) for r in rows] == list(range(1, 9))  # no episode lost, none twice
    assert rows[:checkpointed] == before  # the episodes already written are kept as they were
    assert [int(r["timesteps"]) for r in rows] == [60 * i for i in range(1, 9)]  # continued, not restarted
    assert result["resumes"] == 1 and result["episodes"] == 8
    assert float(rows[-1]["wall_time"]) >= float(before[-1]["wall_time"])
    # and what an uninterrupted run writes, but for the wall times
    whole = tmp_path / "whole"
    run_spec(spec, whole, executor="serial")
    for name in ("episodes.csv", "eval.csv"):
        assert rows_but_wall_time(folder / name) == rows_but_wall_time(cfg.folder(whole) / name), name


def test_a_finished_run_is_extended_when_the_spec_asks_for_more_episodes(tmp_path):
    out = tmp_path / "out"
    spec = load_spec(write_spec(tmp_path, name="extend", episodes=3, seeds="[0]", extra_variant=False, checkpoint_every=2))
    (cfg,) = spec.runs()
    run_spec(spec, out, executor="serial")
    first = read_rows(cfg.folder(out) / "episodes.csv")
    assert len(first) == 3 and run_spec(spec, out, executor="serial")[0]["episodes"] == 3  # finished: skipped
    longer = load_spec(write_spec(tmp_path, name="extend", episodes=5, seeds="[0]", extra_variant=False, checkpoint_every=2))
    (result,) = run_spec(longer, out, executor="serial")
    rows = read_rows(cfg.folder(out) / "episodes.csv")
    assert result["episodes"] == 5 and result["resumes"] == 1
    assert rows[:3] == first and [int(r["timesteps"]) for r in rows] == [50 * i for i in range(1, 6)]


def test_a_run_past_its_deadline_stops_at_a_checkpoint_and_resumes_from_it(tmp_path):
    from sb3_mpqdpg.experiments import run_one

    out = tmp_path / "out"
    spec = load_spec(write_spec(tmp_path, name="deadline", episodes=6, seeds="[0]", extra_variant=False, checkpoint_every=2))
    (cfg,) = spec.runs()
    folder = cfg.folder(out)
    stopped = run_one(cfg, out, deadline=time.time())  # already past: trains to its first checkpoint
    assert stopped["stopped"] and stopped["episodes"] == 2 and stopped["timesteps"] == 100
    assert json.loads((folder / "checkpoint" / "state.json").read_text())["episodes"] == 2
    assert [int(r["episode"]) for r in read_rows(folder / "episodes.csv")] == [1, 2]
    assert not (folder / "done.json").exists() and not (folder / "model.zip").exists()
    first = read_rows(folder / "episodes.csv")

    (result,) = run_spec(spec, out, executor="serial")  # no limit: goes on from the checkpoint
    rows = read_rows(folder / "episodes.csv")
    assert result["episodes"] == 6 and result["resumes"] == 1 and "stopped" not in result
    assert rows[:2] == first and [int(r["timesteps"]) for r in rows] == [50 * i for i in range(1, 7)]


def test_no_run_starts_after_the_time_limit(tmp_path, capsys):
    import ray

    spec = load_spec(write_spec(tmp_path, name="late", episodes=2, seeds="[0]"))
    out = tmp_path / "out"
    assert run_spec(spec, out, executor="serial", time_limit=0) == []
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:
        assert run_spec(spec, out, time_limit=0) == []
    finally:
        ray.shutdown()
    err = capsys.readouterr().err
    for cfg in spec.runs():
        assert err.count(f"not started {cfg.name}: the time limit has passed") == 2
        assert f"running={cfg.name}" not in err  # the progress bar does not show it as running either
        assert not (cfg.folder(out) / "episodes.csv").exists()
    with pytest.raises(ValueError, match="time_limit"):
        run_spec(spec, out, executor="serial", time_limit=-1)


@pytest.mark.skipif(sys.platform == "win32", reason="runs are locked with fcntl.flock")
def test_a_run_another_process_is_training_is_skipped_not_written_into(tmp_path, capsys):
    from sb3_mpqdpg.experiments import RunLockedError, run_one

    spec = load_spec(write_spec(tmp_path, name="locked", episodes=1, seeds="[0]"))
    out = tmp_path / "out"
    busy, free = spec.runs()
    folder = busy.folder(out)
    folder.mkdir(parents=True)
    holder = subprocess.Popen([sys.executable, "-c", (
        "import fcntl, os, sys, time\n"
        f"f = open({str(folder / 'run.lock')!r}, 'a+'); fcntl.flock(f, fcntl.LOCK_EX)\n"
        "f.truncate(0); f.write(str(os.getpid())); f.flush(); print('held', flush=True); time.sleep(120)")],
        stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(RunLockedError, match=f"pid {holder.pid}"):
            run_one(busy, out)
        results = run_spec(spec, out, executor="serial")
        assert [r["run"]["variant"] for r in results] == [free.variant]
        assert f"skipped {busy.name}" in capsys.readouterr().err
        assert not (folder / "episodes.csv").exists()  # nothing written into the busy run
        import ray

        ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
        try:  # on Ray, the task's RunLockedError comes back through ray.get
            assert [r["run"]["variant"] for r in run_spec(spec, out)] == [free.variant]
        finally:
            ray.shutdown()
        assert f"skipped {busy.name}: {folder} is being run by another process (pid {holder.pid})" in capsys.readouterr().err
        assert not (folder / "episodes.csv").exists()
    finally:
        holder.kill()
        holder.wait()
    (result,) = [r for r in run_spec(spec, out, executor="serial") if r["run"]["variant"] == busy.variant]
    assert result["episodes"] == 1  # its lock went with its process: the run goes on


def test_a_failing_run_does_not_stop_the_others_and_is_named_at_the_end(tmp_path, capsys):
    import ray

    from sb3_mpqdpg.experiments import RunsFailedError
    from sb3_mpqdpg.experiments.__main__ import main

    def spec_file(n_actors):
        path = write_spec(tmp_path, name="failing", episodes=1, seeds="[0]")
        text = path.read_text().replace("hyperparams: {n_actors: 2", f"hyperparams: {{n_actors: {n_actors}")
        path.write_text(text.replace("  ddpg: {", "  zz-ddpg: {").replace("baseline: ddpg", "baseline: zz-ddpg"))
        return path  # the failing run (mpqdpg-n2) comes first in the queue, the good one (zz-ddpg) after it

    path = spec_file(0)
    spec = load_spec(path)
    out = tmp_path / "out"
    bad, good = sorted(spec.runs(), key=lambda r: r.name)
    assert bad.variant == "mpqdpg-n2"
    with pytest.raises(RunsFailedError) as caught:
        run_spec(spec, out, executor="serial", only=[bad.name, good.name])
    assert caught.value.failures == {bad.name: "ValueError: n_actors must be an integer >= 1, got 0"}
    assert [r["run"]["variant"] for r in caught.value.results] == ["zz-ddpg"]  # it ran after the failure
    assert "Traceback" in (log := (bad.folder(out) / "error.log").read_text()) and "n_actors must be" in log
    assert f"failed {bad.name}: ValueError" in capsys.readouterr().err
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:  # on Ray, the task's exception comes back through ray.get, with the task's traceback
        (bad.folder(out) / "error.log").unlink()
        with pytest.raises(RunsFailedError, match=bad.name) as caught:
            run_spec(spec, out)
        assert list(caught.value.failures) == [bad.name] and len(caught.value.results) == 1
        assert "n_actors must be an integer >= 1" in (bad.folder(out) / "error.log").read_text()
    finally:
        ray.shutdown()
    with pytest.raises(SystemExit) as exited:  # the command line exits with status 1, naming the run
        main(["run", str(path), "--out", str(out), "--executor", "serial"])
    assert exited.value.code == 1
    captured = capsys.readouterr()
    assert "1 runs finished (2 in the spec)" in captured.out and f"{bad.name}: ValueError" in captured.err
    spec = load_spec(spec_file(2))  # mended: the run goes on and its error.log goes
    assert len(run_spec(spec, out, executor="serial")) == 2
    assert not (bad.folder(out) / "error.log").exists()


def test_reward_scale_changes_what_is_learned_not_what_is_reported(tmp_path):
    import pickle

    path = tmp_path / "scaled.yml"
    path.write_text(f"""name: scaled
episodes: 2
seeds: [0]
trajectories: [RT2]
checkpoint_every: 1
eval_every: 5
eval_episodes: 1
env_kwargs: {{episode_steps: 40}}
variants:
  scaled: {{algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, reward_scale: 0.01, hyperparams: {SMALL}}}
""")
    spec = load_spec(path)
    (cfg,) = spec.runs()
    assert cfg.reward_scale == 0.01
    run_spec(spec, tmp_path / "out", executor="serial")
    folder = cfg.folder(tmp_path / "out")
    first = float(read_rows(folder / "episodes.csv")[0]["total_reward"])
    with open(folder / "checkpoint" / "replay_buffer.pkl", "rb") as f:
        buffer = pickle.load(f)
    learned = float(buffer.rewards[:40].sum())
    assert learned == pytest.approx(0.01 * first, rel=1e-4)  # the buffer holds scaled rewards
    with pytest.raises(ValueError, match="reward_scale"):
        path.write_text(path.read_text().replace("reward_scale: 0.01", "reward_scale: -1"))
        load_spec(path)


def test_snapshots_are_kept_every_k_episodes_and_retaken_after_a_resume(tmp_path, capsys):
    import gymnasium as gym

    from sb3_mpqdpg import diagnostics
    from sb3_mpqdpg.baselines import PaperDDPG
    from sb3_mpqdpg.rollout import run_episode
    from sb3_mpqdpg.experiments.training import eval_starts

    path = write_spec(tmp_path, name="snap", episodes=4, seeds="[0]", extra_variant=False, checkpoint_every=2)
    path.write_text(path.read_text().replace("eval_episodes: 1\n", "eval_episodes: 1\nsnapshot_every: 2\n"))
    spec = load_spec(path)
    (cfg,) = spec.runs()
    out = tmp_path / "out"
    run_spec(spec, out, executor="serial")
    snapshots = cfg.folder(out) / "snapshots"
    assert sorted(p.name for p in snapshots.iterdir()) == ["episode_00002.zip", "episode_00004.zip"]
    last = PaperDDPG.load(snapshots / "episode_00004.zip", device="cpu")  # the policy evaluated at episode 4:
    (start,) = eval_starts(cfg)
    replay = run_episode(last, gym.make(cfg.env_id, **cfg.env_kwargs), seed=0, options=start)
    assert replay.total_reward == float(read_rows(cfg.folder(out) / "eval.csv")[-1]["eval_reward"])
    (snapshots / "episode_00005.zip").write_bytes(b"taken after the last checkpoint, then lost in a crash")
    path.write_text(path.read_text().replace("episodes: 4", "episodes: 6"))
    run_spec(load_spec(path), out, executor="serial")  # extended from the checkpoint of episode 4
    assert sorted(p.name for p in snapshots.iterdir()) == ["episode_00002.zip", "episode_00004.zip", "episode_00006.zip"]
    table = diagnostics.over_training(cfg.folder(out), samples=10)
    assert "### RT1 / ddpg / seed 0" in table and [line.split(" |")[0] for line in table.splitlines()[-3:]] == [
        "| 2",
        "| 4",
        "| 6",
    ]
    bare = tmp_path / "bare"
    bare.mkdir()
    (bare / "config.json").write_bytes((cfg.folder(out) / "config.json").read_bytes())
    with pytest.raises(ValueError, match="no snapshots"):
        diagnostics.over_training(bare, samples=10)
    with pytest.raises(ValueError, match="not an experiment run folder"):
        diagnostics.over_training(tmp_path, samples=10)


def test_what_git_keeps_of_a_results_folder_rebuilds_the_report_and_resumes_nothing_twice(tmp_path):
    """A results folder committed under experiments/results/ (its .gitignore as the repository's) and
    cloned elsewhere: the clone reports the same tables, skips the finished run, and refuses to train
    the unfinished one over its rows (its model and replay buffer are not in git)."""
    from sb3_mpqdpg.experiments import RunsFailedError, export_agent, run_one

    spec = load_spec(write_spec(tmp_path, name="kept", episodes=4, seeds="[0, 1]", extra_variant=False, checkpoint_every=2))
    source = tmp_path / "source"
    out = source / "experiments" / "results" / "kept"
    done, unfinished = spec.runs()
    run_one(done, out)
    assert run_one(unfinished, out, deadline=time.time())["stopped"]
    (out.parent / ".gitignore").write_text((REPO / "experiments" / "results" / ".gitignore").read_text())

    def git(*args, cwd=source):
        subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=cwd, check=True, capture_output=True)

    git("init", "-q")
    git("add", "-A")
    git("commit", "-q", "-m", "results")
    git("clone", "-q", str(source), str(tmp_path / "clone"), cwd=tmp_path)
    cloned = tmp_path / "clone" / "experiments" / "results" / "kept"
    kept = sorted(str(p.relative_to(cloned)) for p in cloned.rglob("*") if p.is_file())
    assert kept == [f"RT1/ddpg/seed_{k}/{name}" for k, names in
                    ((0, ["best_eval.npz", "checkpoint/state.json", "config.json", "done.json", "episodes.csv", "eval.csv"]),
                     (1, ["best_eval.npz", "checkpoint/state.json", "config.json", "episodes.csv", "eval.csv"]))
                    for name in names]  # fmt: skip
    assert report(spec, cloned, tmp_path / "figures") == report(spec, out, tmp_path / "figures")
    with pytest.raises(ValueError, match=r"scored best .* is not here: export on the machine that trained it"):
        export_agent(spec, cloned, "ddpg", "RT1", tmp_path / "agents")

    rows = {cfg.name: read_rows(cfg.folder(cloned) / "episodes.csv") for cfg in spec.runs()}
    with pytest.raises(RunsFailedError) as caught:
        run_spec(spec, cloned, executor="serial")
    assert [r["episodes"] for r in caught.value.results] == [4]  # the finished run: skipped, not trained again
    assert list(caught.value.failures) == [unfinished.name]
    assert "checkpoint/model.zip and replay_buffer.pkl is missing" in caught.value.failures[unfinished.name]
    assert {cfg.name: read_rows(cfg.folder(cloned) / "episodes.csv") for cfg in spec.runs()} == rows


def test_a_run_stopped_and_resumed_twice_writes_what_an_uninterrupted_run_writes(tmp_path):
    """Bit for bit (but for the wall times): the checkpoint holds every random generator and the
    training env, so where a run is stopped does not change its numbers; for DDPG and MPQ-DPG."""
    from sb3_mpqdpg.experiments import run_one

    spec = load_spec(write_spec(tmp_path, name="same", episodes=6, seeds="[0]", checkpoint_every=2))
    for cfg in spec.runs():
        whole, cut = tmp_path / "whole", tmp_path / "cut"
        run_one(cfg, whole)
        assert run_one(cfg, cut, deadline=time.time())["episodes"] == 2
        assert run_one(cfg, cut, deadline=time.time())["episodes"] == 4
        assert run_one(cfg, cut)["resumes"] == 2
        for name in ("episodes.csv", "eval.csv"):
            expected, got = (rows_but_wall_time(cfg.folder(o) / name) for o in (whole, cut))
            assert got == expected and len(got) == {"episodes.csv": 6, "eval.csv": 3}[name], (cfg.name, name)


@pytest.mark.parametrize("crash_at", ["random_state", "swap"])
def test_a_crash_while_a_checkpoint_is_written_loses_nothing(tmp_path, monkeypatch, crash_at):
    """The process dies in its second checkpoint: after the model and the replay buffer of episode 4
    are written (but not the rest), or between the renames that swap the new checkpoint in. The next
    run resumes from a whole checkpoint and writes what an uninterrupted run writes."""
    from sb3_mpqdpg.experiments import checkpoints, run_one

    spec = load_spec(write_spec(tmp_path, name="crash", episodes=6, seeds="[0]", extra_variant=False, checkpoint_every=2))
    (cfg,) = spec.runs()
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    run_one(cfg, whole)

    class Crash(Exception):
        pass

    calls = {"n": 0}
    if crash_at == "random_state":
        original = checkpoints.save_random_state

        def crashing(model, ckpt):
            calls["n"] += 1
            if calls["n"] == 2:
                raise Crash
            original(model, ckpt)

        monkeypatch.setattr(checkpoints, "save_random_state", crashing)
    else:
        original = os.replace

        def crashing(src, dst):
            if Path(src).name == "checkpoint.new":
                calls["n"] += 1
                if calls["n"] == 2:
                    raise Crash
            original(src, dst)

        monkeypatch.setattr(checkpoints.os, "replace", crashing)
    with pytest.raises(Crash):
        run_one(cfg, cut)
    monkeypatch.undo()
    assert not (cfg.folder(cut) / "done.json").exists()
    assert run_one(cfg, cut)["resumes"] == 1
    assert sorted(p.name for p in cfg.folder(cut).iterdir() if p.name.startswith("checkpoint")) == ["checkpoint"]
    for name in ("episodes.csv", "eval.csv"):
        expected, got = (rows_but_wall_time(cfg.folder(o) / name) for o in (whole, cut))
        assert got == expected and len(got) == {"episodes.csv": 6, "eval.csv": 3}[name], name


def test_a_run_whose_checkpoint_a_clone_lacks_is_rebuilt_from_episode_0_and_goes_on_as_it_would_have(tmp_path):
    """--rebuild-checkpoints: the run is trained again beside its rows (stopped and resumed on the way),
    its checkpoint swapped in, and its extension writes what a run never interrupted writes."""
    from sb3_mpqdpg.experiments import run_one

    short = load_spec(write_spec(tmp_path, name="lost", episodes=4, seeds="[0]", extra_variant=False, checkpoint_every=2))
    longer = load_spec(write_spec(tmp_path, name="lost", episodes=6, seeds="[0]", extra_variant=False, checkpoint_every=2))
    (cfg4,), (cfg6,) = short.runs(), longer.runs()
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    run_one(cfg6, whole)
    run_one(cfg4, cut)
    folder = cfg4.folder(cut)
    _clone_without_models(folder)
    kept = {name: read_rows(folder / name) for name in ("episodes.csv", "eval.csv")}

    with pytest.raises(FileNotFoundError, match="--rebuild-checkpoints"):
        run_one(cfg6, cut)
    assert run_one(cfg4, cut)["episodes"] == 4  # still finished for the shorter spec: done.json kept
    stopped = run_one(cfg6, cut, deadline=time.time(), rebuild=True)  # to the rebuild's first checkpoint
    assert stopped["stopped"] and stopped["episodes"] == 2 and stopped["rebuilding"] == 4
    assert len(read_rows(folder / "rebuild" / "episodes.csv")) == 2
    assert {name: read_rows(folder / name) for name in kept} == kept  # the kept rows untouched meanwhile
    assert table_rows(short, cut)[1] == [] and "| RT1/ddpg/seed_0 | 4 | yes |" in runs_table(short, cut)  # nor missing
    (folder / "done.json").unlink()  # as a crash after the last checkpoint, or a spec carrying the run on, leaves it
    assert table_rows(short, cut)[1] == [] and "| RT1/ddpg/seed_0 | 4 | yes |" in runs_table(short, cut)

    result = run_one(cfg6, cut, rebuild=True)
    assert result["episodes"] == 6 and not (folder / "rebuild").exists()
    assert (folder / "best_model.zip").exists()  # the best evaluation's model, rebuilt with the run
    rows = {name: read_rows(folder / name) for name in kept}
    for name in kept:
        assert rows[name][: len(kept[name])] == kept[name], name  # as kept, wall times too
        # the extension is an uninterrupted run's
        assert rows_but_wall_time(folder / name) == rows_but_wall_time(cfg6.folder(whole) / name), name
    final = json.loads((folder / "checkpoint" / "state.json").read_text())
    assert final["resumed_at"] == [4] and final["rebuilt"]["episodes"] == 4 and final["resumes"] == 1


def test_a_rebuild_that_writes_other_rows_than_the_kept_ones_stops_and_says_where(tmp_path):
    from sb3_mpqdpg.experiments import RebuildMismatchError, run_one

    (cfg,) = load_spec(
        write_spec(tmp_path, name="tampered", episodes=4, seeds="[0]", extra_variant=False, checkpoint_every=2)
    ).runs()
    out = tmp_path / "out"
    run_one(cfg, out)
    folder = cfg.folder(out)
    _clone_without_models(folder)
    rows = read_rows(folder / "episodes.csv")
    rows[1]["total_reward"] = str(float(rows[1]["total_reward"]) + 1e-9)  # episode 2 as no run writes it
    with open(folder / "episodes.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    longer = load_spec(write_spec(tmp_path, name="tampered", episodes=6, seeds="[0]", extra_variant=False, checkpoint_every=2))
    with pytest.raises(RebuildMismatchError, match=r"episode 2 of episodes\.csv"):
        run_one(longer.runs()[0], out, deadline=time.time(), rebuild=True)
    assert read_rows(folder / "episodes.csv") == rows and not (folder / "checkpoint" / "model.zip").exists()


def test_eval_seed_evaluates_on_the_controllers_starts_and_totals_stay_in_paper_units(tmp_path):
    from sb3_mpqdpg.experiments.training import eval_starts

    small = "{policy_kwargs: {net_arch: [8, 8]}, learning_starts: 60}"  # the first episode acts at random
    spec_file = tmp_path / "tracking.yml"
    spec_file.write_text(
        "name: tracking\nepisodes: 2\nseeds: [0]\ntrajectories: [RT1]\ncheckpoint_every: 1\neval_every: 2\n"
        "eval_episodes: 3\neval_seed: 0\nenv_kwargs: {episode_steps: 40, observation: tracking}\nvariants:\n"
        f"  paper: {{algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {small}}}\n"
        f"  log: {{algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {small}, env_kwargs: {{reward: log}}}}\n"
    )
    spec = load_spec(spec_file)
    paper, log = spec.runs()
    assert eval_starts(paper) == [0, 1, 2]  # reset(seed=0..2), as `evaluate --seed 0`
    assert eval_starts(dataclasses.replace(paper, eval_seed=None))[0] != 0  # the paper's fixed start first
    out = tmp_path / "out"
    run_spec(spec, out, executor="serial")
    # the first episode (40 steps < learning_starts = 60) acts from the same seeded samples under both rewards,
    # so its eq. (15) total is the same although one run learned from -log(1 + cost)
    first = [read_rows(cfg.folder(out) / "episodes.csv")[0]["total_reward"] for cfg in (paper, log)]
    assert first[0] == first[1] and float(first[0]) < -1.0
    assert [len(read_rows(cfg.folder(out) / "eval.csv")) for cfg in (paper, log)] == [1, 1]
    good = spec_file.read_text()
    for bad in ("-1", "1.5", "yes"):
        spec_file.write_text(good.replace("eval_seed: 0", f"eval_seed: {bad}"))
        with pytest.raises(ValueError, match="eval_seed"):
            load_spec(spec_file)


def test_a_run_with_actor_averaging_also_evaluates_its_live_actors(tmp_path):
    spec_file = tmp_path / "avg.yml"
    small = "{policy_kwargs: {net_arch: [8, 8]}, learning_starts: 30}"
    spec_file.write_text(
        "name: avg\nepisodes: 4\nseeds: [0]\ntrajectories: [RT1]\ncheckpoint_every: 2\neval_every: 2\n"
        "eval_episodes: 2\neval_seed: 0\nenv_kwargs: {episode_steps: 40}\nvariants:\n"
        f"  plain: {{algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {small}}}\n"
        f"  avg: {{algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {small[:-1]}, actor_averaging: 0.01}}}}\n"
    )
    spec = load_spec(spec_file)
    out = tmp_path / "out"
    run_spec(spec, out, executor="serial")
    plain, avg = (cfg.folder(out) for cfg in spec.runs())
    assert not (plain / "eval_live.csv").exists()

    # training is the same to the bit, so the averaged run's live actors score what the plain run's policy scores
    def totals(folder):
        return [row["total_reward"] for row in read_rows(folder / "episodes.csv")]

    assert totals(avg) == totals(plain) and len(totals(avg)) == 4
    assert read_rows(avg / "eval_live.csv") == read_rows(plain / "eval.csv")
    assert read_rows(avg / "eval.csv") != read_rows(plain / "eval.csv")


def test_a_generalist_trains_on_random_references_and_is_evaluated_on_rt1_and_rt2_on_its_own_options(tmp_path):
    import gymnasium as gym

    from sb3_mpqdpg import MPQDPG
    from sb3_mpqdpg.rollout import run_episode

    spec_file = tmp_path / "general.yml"
    spec_file.write_text(
        "name: general\nepisodes: 2\nseeds: [0]\ntrajectories: [Random]\ncheckpoint_every: 1\neval_every: 2\n"
        "eval_episodes: 2\neval_seed: 0\nenv_kwargs: {episode_steps: 40, observation: tracking, reward: log}\nvariants:\n"
        f"  general: {{algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, hyperparams: {SMALL}, eval_trajectories: [RT1, RT2]}}\n"
    )
    spec = load_spec(spec_file)
    (cfg,) = spec.runs()
    assert cfg.env_id == "RemusTracking-Random-v0" and cfg.eval_trajectories == ("RT1", "RT2")
    out = tmp_path / "out"
    run_spec(spec, out, executor="serial")
    folder = cfg.folder(out)
    model = MPQDPG.load(folder / "best_model.zip", device="cpu")  # saved at the run's one evaluation (episode 2)
    kwargs = {"episode_steps": 40, "observation": "tracking", "reward": "log"}
    for name, env_id in (
        ("eval.csv", cfg.env_id),
        ("eval_RT1.csv", "RemusTracking-RT1-v0"),
        ("eval_RT2.csv", "RemusTracking-RT2-v0"),
    ):
        (row,) = read_rows(folder / name)
        env = gym.make(env_id, **kwargs)
        expected = np.mean([run_episode(model, env, seed=s).total_reward for s in (0, 1)])  # eq. (15) totals
        assert float(row["eval_reward"]) == pytest.approx(expected, rel=1e-9), name
    bad = spec_file.read_text().replace("eval_trajectories: [RT1, RT2]", "eval_trajectories: [RT3]")
    spec_file.write_text(bad)
    with pytest.raises(ValueError, match="eval_trajectories"):
        load_spec(spec_file)


def test_bad_cluster_input_is_named_within_seconds_never_a_hang(tmp_path):
    import socket

    import ray

    spec = load_spec(write_spec(tmp_path, name="nowhere", episodes=1, seeds="[0]", extra_variant=False))
    with socket.socket() as s:  # a port nobody listens at
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    started = time.time()
    with pytest.raises(ValueError, match=f"no Ray cluster answers at '127.0.0.1:{port}'"):
        run_spec(spec, tmp_path / "out", address=f"127.0.0.1:{port}")
    assert time.time() - started < 30
    with pytest.raises(ValueError, match="--address must be HOST:PORT"):
        run_spec(spec, tmp_path / "out", address="headnode")
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    for executor in ("serial", "ray"):
        with pytest.raises(ValueError, match=f"the results folder {blocker / 'out'} cannot be written"):
            run_spec(spec, blocker / "out", executor=executor)
    ray.init(num_cpus=0, include_dashboard=False, log_to_driver=False)
    try:  # a cluster without a CPU would queue the runs forever
        with pytest.raises(ValueError, match="has no CPU to train a run on"):
            run_spec(spec, tmp_path / "out")
    finally:
        ray.shutdown()


def test_a_run_whose_ray_worker_is_killed_is_started_again_and_resumes_from_its_checkpoint(tmp_path):
    spec_path = write_spec(tmp_path, name="retry", episodes=8, seeds="[0]", extra_variant=False, checkpoint_every=2, steps=60)
    spec = load_spec(spec_path)
    (cfg,) = spec.runs()
    out = tmp_path / "out"
    folder = cfg.folder(out)
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-m", "sb3_mpqdpg.experiments", "run", str(spec_path), "--out", str(out),
                             "--num-cpus", "1"], cwd=REPO, env=env, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        state_file, deadline, worker = folder / "checkpoint" / "state.json", time.time() + 240, None
        while time.time() < deadline and worker is None:
            if state_file.exists() and json.loads(state_file.read_text())["episodes"] >= 2:
                worker = int((folder / "run.lock").read_text())  # the Ray worker training the run
            time.sleep(0.2)
        assert worker is not None and worker != proc.pid
        os.kill(worker, signal.SIGKILL)
        _, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 0, err[-3000:]
    done = json.loads((folder / "done.json").read_text())
    assert done["episodes"] == 8 and done["resumes"] == 1  # started again by Ray, from the checkpoint
    whole = tmp_path / "whole"
    run_spec(spec, whole, executor="serial")
    for name in ("episodes.csv", "eval.csv"):
        kept, uninterrupted = (rows_but_wall_time(f / name) for f in (folder, cfg.folder(whole)))
        assert [int(r["episode"]) for r in kept] == [int(r["episode"]) for r in uninterrupted]  # each episode once
        assert kept == uninterrupted, name


def test_every_ray_node_is_asked_whether_it_can_write_the_results_folder(tmp_path, monkeypatch):
    import ray

    from sb3_mpqdpg.experiments import scheduling

    spec = load_spec(write_spec(tmp_path, name="probe", episodes=1, seeds="[0]", extra_variant=False))
    out = tmp_path / "out"
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:
        scheduling.check_every_node_writes(out.parent)  # the node can
        (tmp_path / "ro").write_text("")  # a "folder" no node can write into: a file
        with pytest.raises(ValueError, match="cannot be written from every node of the cluster"):
            scheduling.check_every_node_writes(tmp_path / "ro")
        assert len(run_spec(spec, out)) == 1
    finally:
        ray.shutdown()


def test_a_cluster_whose_cpus_are_busy_says_so_and_runs_once_one_is_free(tmp_path, capsys):
    import ray

    spec = load_spec(write_spec(tmp_path, name="busy", episodes=1, seeds="[0]", extra_variant=False))
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:

        def hold(seconds):
            time.sleep(seconds)

        busy = ray.remote(num_cpus=1)(hold).remote(8)  # other work holds the one CPU
        deadline = time.monotonic() + 60
        while ray.available_resources().get("CPU", 0) > 0 and time.monotonic() < deadline:
            time.sleep(0.1)  # until it holds it (on a loaded machine the task starts late)
        assert len(run_spec(spec, tmp_path / "out")) == 1
        ray.get(busy)
    finally:
        ray.shutdown()
    assert "no CPU of the cluster (local) is free now (1 in all" in capsys.readouterr().err


def test_a_cluster_whose_cpus_stay_busy_is_an_error_within_the_wait(tmp_path, monkeypatch):
    import ray

    from sb3_mpqdpg.experiments import scheduling

    monkeypatch.setattr(scheduling, "CPU_WAIT", 3.0)
    spec = load_spec(write_spec(tmp_path, name="stuck", episodes=1, seeds="[0]", extra_variant=False))
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:

        def hold(seconds):
            time.sleep(seconds)

        busy = ray.remote(num_cpus=1)(hold).remote(30)
        time.sleep(3)
        started = time.time()
        with pytest.raises(ValueError, match="no CPU of the Ray cluster \\(local\\) came free within 3 s"):
            run_spec(spec, tmp_path / "out")
        assert time.time() - started < 20
        ray.cancel(busy, force=True)
    finally:
        ray.shutdown()


def test_a_run_with_init_from_starts_from_that_models_weights(tmp_path):
    import torch as th
    from stable_baselines3 import DDPG

    published = "trained_agents/ddpg/{env_id}_1/{env_id}.zip"
    path = tmp_path / "warm.yml"
    path.write_text("name: warm\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\ncheckpoint_every: 1\neval_every: 1\n"
                    "eval_episodes: 1\nenv_kwargs: {episode_steps: 20, observation: tracking, reward: log}\nvariants:\n"
                    f"  warm: {{algo: ddpg, conf: zoo_configs/ddpg.yml, init_from: '{published}', hyperparams: {{learning_starts: 1000}}}}\n")  # fmt: skip
    spec = load_spec(path)
    run_spec(spec, tmp_path / "out")
    trained = DDPG.load(tmp_path / "out" / "RT1" / "warm" / "seed_0" / "model.zip", device="cpu")
    source = DDPG.load(REPO / published.format(env_id="RemusTracking-RT1-v0"), device="cpu")
    for a, b in zip(trained.policy.state_dict().values(), source.policy.state_dict().values(), strict=True):
        assert th.equal(a, b)  # no gradient step yet (learning_starts): the published weights, as loaded
    bad = tmp_path / "bad.yml"
    bad.write_text(path.read_text().replace("ddpg/{env_id}_1", "ddpg/{env_id}_9"))
    negative = tmp_path / "negative.yml"
    negative.write_text(path.read_text().replace("init_from:", "critic_warmup: -5, init_from:"))
    with pytest.raises(ValueError, match="critic_warmup must be an integer >= 0"):
        load_spec(negative)
    with pytest.raises(ValueError, match="init_from 'trained_agents/ddpg/RemusTracking-RT1-v0_9"):
        load_spec(bad)


def test_critic_warmup_holds_the_actor_while_the_critics_learn(tmp_path):
    import torch as th
    from stable_baselines3 import TD3

    published = "trained_agents/td3/{env_id}_1/{env_id}.zip"
    variant = (f"{{algo: td3, conf: zoo_configs/td3.yml, init_from: '{published}', critic_warmup: WARMUP, "
               "hyperparams: {learning_starts: 5}}")  # fmt: skip
    (tmp_path / "warmup.yml").write_text(
        "name: warmup\nepisodes: 2\nseeds: [0]\ntrajectories: [RT1]\ncheckpoint_every: 1\neval_every: 2\n"
        "eval_episodes: 1\nenv_kwargs: {episode_steps: 20, observation: tracking, reward: log}\nvariants:\n"
        f"  held: {variant.replace('WARMUP', '1000')}\n  free: {variant.replace('WARMUP', '0')}\n"
    )
    run_spec(load_spec(tmp_path / "warmup.yml"), tmp_path / "out", executor="serial")
    source = TD3.load(REPO / published.format(env_id="RemusTracking-RT1-v0"), device="cpu")
    for name, actor_held in (("held", True), ("free", False)):  # 40 steps, 35 of them with a gradient step
        trained = TD3.load(tmp_path / "out" / "RT1" / name / "seed_0" / "model.zip", device="cpu")
        same = [th.equal(a, b) for a, b in zip(trained.actor.parameters(), source.actor.parameters(), strict=True)]
        assert same == [actor_held] * len(same)  # every actor weight as loaded, or every one moved
        critics = zip(trained.critic.parameters(), source.critic.parameters(), strict=True)
        assert not all(th.equal(a, b) for a, b in critics)  # the critics learn either way
    from sb3_mpqdpg import MPQDPG

    mpqdpg = (tmp_path / "warmup.yml").read_text().replace("td3", "mpqdpg")  # the published agent acts with an average
    (tmp_path / "mpqdpg.yml").write_text(mpqdpg.replace("learning_starts: 5", "learning_starts: 5, actor_averaging: 0.0001"))
    run_spec(load_spec(tmp_path / "mpqdpg.yml"), tmp_path / "out_mpqdpg", executor="serial")
    source = MPQDPG.load(REPO / published.replace("td3", "mpqdpg").format(env_id="RemusTracking-RT1-v0"), device="cpu")
    for name, actor_held in (("held", True), ("free", False)):  # MPQ-DPG's actors' loss goes through autograd.grad
        trained = MPQDPG.load(tmp_path / "out_mpqdpg" / "RT1" / name / "seed_0" / "model.zip", device="cpu")
        same = [th.equal(a, b) for a, b in zip(trained.actor.parameters(), source.actor.parameters(), strict=True)]
        assert all(same) if actor_held else not any(same[-2:])  # the drawn actors' last layers move when free
        critics = zip(trained.critic.parameters(), source.critic.parameters(), strict=True)
        assert not all(th.equal(a, b) for a, b in critics)


def test_a_mixture_trains_partly_in_still_water_and_is_evaluated_under_its_disturbances(tmp_path):
    import csv

    from envs.scenarios import scenario_kwargs
    from sb3_mpqdpg.evaluate import run_controllers

    (tmp_path / "mix.yml").write_text(
        "name: mix\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\ncheckpoint_every: 1\neval_every: 1\n"
        "eval_episodes: 1\neval_seed: 0\nenv_kwargs: {episode_steps: 20, observation: tracking, reward: log}\n"
        "variants:\n  calm: {algo: ddpg, conf: zoo_configs/ddpg.yml, scenario: sensor-noise,\n"
        "         env_kwargs: {disturbance_probability: 0.0}, hyperparams: {learning_starts: 1000}}\n"
    )
    run_spec(load_spec(tmp_path / "mix.yml"), tmp_path / "out", executor="serial")  # no update: the saved policy
    folder = tmp_path / "out" / "RT1" / "calm" / "seed_0"
    with open(folder / "eval.csv") as f:
        evaluated = float(next(csv.DictReader(f))["eval_reward"])
    model = f"ddpg:{folder / 'model.zip'}"
    noisy, calm = (run_controllers([model], "RemusTracking-RT1-v0", [(0, None)], {"episode_steps": 20, **kwargs})
                   for kwargs in (scenario_kwargs("sensor-noise"), {}))  # fmt: skip
    assert evaluated == pytest.approx(next(iter(noisy.values()))[0].total_reward, rel=1e-9)
    assert evaluated != pytest.approx(next(iter(calm.values()))[0].total_reward, rel=1e-6)
