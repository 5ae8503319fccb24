"""The experiment runner (Ray, checkpoints, resume) and the report's statistics."""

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
import yaml

from sb3_mpqdpg.experiments import load_spec, markdown_table, report, run_spec, table_rows
from sb3_mpqdpg.experiments.report import PAPER_TABLE_I, best_eval_within, runs_table, seeds_table
from sb3_mpqdpg.experiments.folders import episodes_written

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


def test_report_statistics_match_a_hand_computation(tmp_path):
    spec = load_spec(write_spec(tmp_path, name="fixed", episodes=6))
    out = tmp_path / "out"
    rewards = {
        ("ddpg", 0): [-900, -800, -700, -600, -500, -400],
        ("ddpg", 1): [-1100, -1000, -900, -800, -700, -600],
        ("mpqdpg-n2", 0): [-500, -400, -300, -200, -100, -150],
        ("mpqdpg-n2", 1): [-700, -600, -500, -400, -300, -250],
    }
    for cfg in spec.runs():
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        with open(folder / "episodes.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["episode", "timesteps", "total_reward", "rms_error", "wall_time"])
            for i, r in enumerate(rewards[(cfg.variant, cfg.seed)]):
                w.writerow([i + 1, 50 * (i + 1), r, 1.0, i])
        (folder / "done.json").write_text(json.dumps({"episodes": 6}))  # as the runner writes it
    rows, missing = table_rows(spec, out)
    assert missing == []
    # by hand: R = seed mean; window = episodes 3..6 (the last two-thirds of 6)
    R_ddpg = np.array([-1000, -900, -800, -700, -600, -500])
    R_mpq = np.array([-600, -500, -400, -300, -200, -200])
    ddpg, mpq = rows[("RT1", "ddpg")], rows[("RT1", "mpqdpg-n2")]
    np.testing.assert_array_equal(mpq.R, R_mpq)
    np.testing.assert_array_equal(ddpg.R, R_ddpg)
    assert ddpg.R_best == -500 and mpq.R_best == -200
    assert ddpg.R_av == pytest.approx(np.mean([-800, -700, -600, -500])) == pytest.approx(-650)
    assert mpq.R_av == pytest.approx(-275)
    assert mpq.std == pytest.approx(np.std([-400, -300, -200, -200]))
    table = markdown_table(spec, out)
    ir = 1 - (-275) / (-650)
    assert f"| mpqdpg-n2 | 2 | 6 | -200.0 | -275.0 | {np.std([-400, -300, -200, -200]):.1f} | {ir:.2f} |" in table
    assert f"{PAPER_TABLE_I['RT1'][2][1]:.2f}" in table  # the paper's R_av for n = 2 beside ours
    runs = runs_table(spec, out)
    assert "| RT1/ddpg/seed_1 | 6 | yes | 5 | 0.83 | 0 | - |" in runs  # wall time 5 s over 6 episodes
    seeds = seeds_table(spec, out)  # seed by seed, over the same window: -187.5 = mean(-300, -200, -100, -150)
    assert "| RT1 | mpqdpg-n2 | 0 | -187.5 | -100.0 | - | 1 | too short / too short |" in seeds
    assert "| RT1 | ddpg | 1 | -750.0 | -600.0 | - | 1 | too short / too short |" in seeds


def test_each_seed_reads_its_own_flattening(tmp_path):
    # a stuck seed's costs dominate the row's seed average, which reads flat; the seed still improving says so
    spec = load_spec(write_spec(tmp_path, name="stuck", episodes=50, extra_variant=False))
    out = tmp_path / "out"
    curves = {0: np.full(50, -1e6), 1: -np.linspace(1000, 100, 50)}
    for cfg in spec.runs():
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        for name, header in (("episodes.csv", ["episode", "timesteps", "total_reward", "rms_error", "wall_time"]),
                             ("eval.csv", ["episode", "timesteps", "eval_reward", "eval_rms_error"])):  # fmt: skip
            with open(folder / name, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(header)
                for i, r in enumerate(curves[cfg.seed]):
                    w.writerow([i + 1, 50 * (i + 1), r, 1.0, i][: len(header)])
        (folder / "done.json").write_text(json.dumps({"episodes": 50}))
    text = report(spec, out)
    assert "| RT1 | ddpg | 50 | 1.00 | flattened | 50 | 1.00 | flattened |" in text  # the row, on the seed average
    last, before = np.median(-curves[1][-10:]), np.median(-curves[1][-20:-10])
    ratio = f"{last / before:.2f} still improving"
    assert f"| RT1 | ddpg | 1 | {np.mean(curves[1][16:]):.1f} | -100.0 | -100.0 (50) | 1 | {ratio} / {ratio} |" in text
    assert "| RT1 | ddpg | 0 | -1000000.0 | -1000000.0 | -1000000.0 (1) | never | 1.00 flattened / 1.00 flattened |" in text


def test_a_row_cut_to_its_shortest_seed_reads_every_seed_to_there(tmp_path):
    # neither seed has its 100 episodes: the row goes to seed 0's 60, and seed 1's evaluations past 60 are not read
    spec = load_spec(write_spec(tmp_path, name="cut", episodes=100, extra_variant=False))
    out = tmp_path / "out"
    lengths = {0: 60, 1: 80}
    curve = np.concatenate([-np.linspace(1000, 100, 60), np.full(20, -1e6)])  # improving to 60, then far worse
    for cfg in spec.runs():
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        rows = "".join(f"{i + 1},{50 * (i + 1)},{curve[i]},1,{i}\n" for i in range(lengths[cfg.seed]))
        (folder / "episodes.csv").write_text("episode,timesteps,total_reward,rms_error,wall_time\n" + rows)
        evals = "".join(f"{i + 1},{50 * (i + 1)},{curve[i]},1\n" for i in range(lengths[cfg.seed]))
        (folder / "eval.csv").write_text("episode,timesteps,eval_reward,eval_rms_error\n" + evals)
    text = report(spec, out)
    assert "| ddpg | 2 | 60 of 100 (unfinished) |" in text
    ratio = f"{np.median(-curve[48:60]) / np.median(-curve[36:48]):.2f}"
    assert f"| RT1 | ddpg | 60 | {ratio} | still improving | 60 | {ratio} | still improving |" in text
    for seed in (0, 1):  # both seeds read to episode 60, training and evaluations alike
        trend = f"{ratio} still improving / {ratio} still improving"
        assert f"| RT1 | ddpg | {seed} | {np.mean(curve[20:60]):.1f} | -100.0 | -100.0 (60) | 1 | {trend} |" in text


def test_came_down_reads_the_trailing_moving_median_of_the_cost():
    from sb3_mpqdpg.experiments.report import came_down_at

    # costs 500, 50, 500, 50, 50, 50; trailing medians over 3: 500, 275, 500, 50, 50, 50
    assert came_down_at(np.array([-500, -50, -500, -50, -50, -50]), window=3, cost=100) == 4
    assert came_down_at(np.array([-50, -50, -500, -500]), window=3, cost=100) is None  # back up at the end
    assert came_down_at(np.array([-50, -60, -70]), window=3, cost=100) == 1
    assert came_down_at(np.array([-500, -50, -50]), window=1, cost=100) == 2


def test_progress_table_holds_the_median_cost_per_block_of_episodes(tmp_path):
    from sb3_mpqdpg.experiments.report import progress_table

    spec = load_spec(write_spec(tmp_path, name="blocks", episodes=6, extra_variant=False))
    out = tmp_path / "out"
    training = {0: [-900, -800, -700, -600, -500, -400], 1: [-1100, -1000, -900, -800, -700, -600]}
    evaluations = {0: [(2, -800), (4, -400), (6, -300)], 1: [(2, -1000), (4, -600), (6, -100)]}
    for cfg in spec.runs():
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        (folder / "episodes.csv").write_text("episode,timesteps,total_reward,rms_error,wall_time\n"
                                             + "".join(f"{i + 1},{50 * (i + 1)},{x},1,{i}\n" for i, x in enumerate(training[cfg.seed])))  # fmt: skip
        (folder / "eval.csv").write_text("episode,timesteps,eval_reward,eval_rms_error\n"
                                         + "".join(f"{e},{50 * e},{x},1\n" for e, x in evaluations[cfg.seed]))  # fmt: skip
        (folder / "done.json").write_text(json.dumps({"episodes": 6}))
    # seed means: training -1000, -900, -800, -700, -600, -500; evaluations -900 (2), -500 (4), -200 (6)
    text = progress_table(spec, out, blocks=3)  # blocks of 2 episodes
    assert "| variant | curve | 1-2 | 3-4 | 5-6 |" in text
    assert "| ddpg | training | 950 | 750 | 550 |" in text and "| ddpg | evaluation | 900 | 500 | 200 |" in text


def write_training_totals(spec, out, rewards):
    """Each run's episodes.csv with ``rewards[(variant, seed)]`` as its totals, and a done.json."""
    for cfg in spec.runs():
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        r = rewards[(cfg.variant, cfg.seed)]
        (folder / "episodes.csv").write_text("episode,timesteps,total_reward,rms_error,wall_time\n"
                                             + "".join(f"{i + 1},{50 * (i + 1)},{x},1,{i}\n" for i, x in enumerate(r)))  # fmt: skip
        (folder / "done.json").write_text("{}")


def test_ir_is_also_given_on_the_seeds_both_rows_hold(tmp_path):
    spec = load_spec(write_spec(tmp_path, name="paired", episodes=3))
    out = tmp_path / "out"
    rewards = {("ddpg", 0): [-90, -60, -60], ("ddpg", 1): [-30, -20, -20], ("mpqdpg-n2", 0): [-90, -30, -30],
               ("mpqdpg-n2", 1): [-50]}  # fmt: skip
    write_training_totals(spec, out, rewards)
    # windows = episodes 2..3; DDPG (both seeds) R = [-60, -40, -40]: R_av -40, on seed 0 -60; n = 2 (seed 0 only) -30
    table = markdown_table(spec, out)
    assert "| mpqdpg-n2 | 1 | 3 | -30.0 | -30.0 | 0.0 | 0.25 (0.50 on seed 0) |" in table  # 1 - 30/40, 1 - 30/60
    assert "RT1/mpqdpg-n2/seed_1: 1 of 3 episodes (not in the table)" in table


def test_a_variant_may_run_longer_than_the_spec_and_is_windowed_on_its_own_episodes(tmp_path):
    path = write_spec(tmp_path, name="longer", episodes=3, seeds="[0]")
    mpq = "n_critics: 2, policy_kwargs: {net_arch: [8, 8]}, learning_starts: 30}"
    path.write_text(path.read_text().replace(mpq + "}", mpq + ", episodes: 6}"))  # the n = 2 variant only
    spec = load_spec(path)
    assert {cfg.variant: cfg.episodes for cfg in spec.runs()} == {"ddpg": 3, "mpqdpg-n2": 6}
    out = tmp_path / "out"
    rewards = {"ddpg": [-90, -60, -30], "mpqdpg-n2": [-900, -600, -300, -200, -100, -100]}
    for cfg in spec.runs():
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        (folder / "episodes.csv").write_text("episode,timesteps,total_reward,rms_error,wall_time\n"
                                             + "".join(f"{i + 1},{50 * (i + 1)},{x},1,{i}\n" for i, x in enumerate(rewards[cfg.variant])))  # fmt: skip
        (folder / "done.json").write_text(json.dumps({"episodes": cfg.episodes}))
    # DDPG: window 2..3, R_av -45; n = 2: window 3..6, R_av -175, IR 1 - 175/45
    table = markdown_table(spec, out)
    assert "| ddpg | 1 | 3 | -30.0 | -45.0 |" in table
    assert f"| mpqdpg-n2 | 1 | 6 | -100.0 | -175.0 | {np.std([-300, -200, -100, -100]):.1f} | {1 - 175 / 45:.2f} |" in table


def test_partial_results_are_reported_as_missing(tmp_path):
    spec = load_spec(write_spec(tmp_path, name="partial", episodes=6, extra_variant=False))
    cfg = spec.runs()[0]
    folder = cfg.folder(tmp_path / "out")
    folder.mkdir(parents=True)
    (folder / "episodes.csv").write_text("episode,timesteps,total_reward,rms_error,wall_time\n1,50,-10,1,0\n2,100,-9,1,1\n")
    table = markdown_table(spec, tmp_path / "out")
    assert "RT1/ddpg/seed_0: 2 of 6 episodes" in table and "RT1/ddpg/seed_1: 0 of 6 episodes" in table
    assert (
        "| ddpg | 1 | 2 of 6 (unfinished) | -9.0 | -9.5 |" in table
    )  # no seed has finished: the partial one, as far as it goes


def test_no_ir_against_or_of_a_row_no_seed_has_finished(tmp_path):
    spec = load_spec(write_spec(tmp_path, name="early", episodes=3, seeds="[0]"))
    out = tmp_path / "out"
    for cfg, rewards in zip(spec.runs(), ([-90, -60], [-90, -30, -30]), strict=True):  # DDPG 2 of 3 episodes, n = 2 done
        folder = cfg.folder(out)
        folder.mkdir(parents=True)
        (folder / "episodes.csv").write_text("episode,timesteps,total_reward,rms_error,wall_time\n"
                                             + "".join(f"{i + 1},{50 * (i + 1)},{x},1,{i}\n" for i, x in enumerate(rewards)))  # fmt: skip
    (spec.runs()[1].folder(out) / "done.json").write_text("{}")
    table = markdown_table(spec, out)
    assert (
        "| ddpg | 1 | 2 of 3 (unfinished) | -60.0 | -75.0 | 15.0 | - |" in table
        and "| mpqdpg-n2 | 1 | 3 | -30.0 | -30.0 | 0.0 | - |" in table
    )
    assert report(spec, tmp_path / "not-started", tmp_path / "figures").count("0 of 3 episodes") == 2


def test_a_seed_still_running_does_not_shorten_the_finished_seeds_row(tmp_path):
    spec = load_spec(write_spec(tmp_path, name="running", episodes=6, extra_variant=False))
    out = tmp_path / "out"
    header = "episode,timesteps,total_reward,rms_error,wall_time\n"
    finished, running = (cfg.folder(out) for cfg in spec.runs())
    for folder, rewards in ((finished, [-60, -50, -40, -30, -20, -10]), (running, [-1000, -1000])):
        folder.mkdir(parents=True)
        (folder / "episodes.csv").write_text(
            header + "".join(f"{i + 1},{50 * (i + 1)},{r},1,{i}\n" for i, r in enumerate(rewards))
        )
    (finished / "done.json").write_text("{}")
    rows, missing = table_rows(spec, out)
    row = rows[("RT1", "ddpg")]
    assert (row.seeds, row.episodes, row.R_av) == (1, 6, pytest.approx(-25.0))  # seed 0 alone, all 6 episodes
    assert missing == ["RT1/ddpg/seed_1: 2 of 6 episodes (not in the table)"]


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
        kept, uninterrupted = (
            [{k: v for k, v in r.items() if k != "wall_time"} for r in read_rows(f / name)]
            for f in (folder, cfg.folder(whole))
        )
        assert kept == uninterrupted, name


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


def test_time_limit_durations_on_the_command_line(tmp_path, capsys):
    from sb3_mpqdpg.experiments.__main__ import main, parse_duration

    assert [parse_duration(t) for t in ("5400", "5400s", "90m", "1.5h", "2h30m", "1h1m1s")] == [
        5400,
        5400,
        5400,
        5400,
        9000,
        3661,
    ]
    for bad in ("", "1d", "-5", "h", "90 minutes"):
        with pytest.raises(ValueError, match="--time-limit"):
            parse_duration(bad)
    spec_path = write_spec(tmp_path, name="cli", episodes=1, seeds="[0]")
    with pytest.raises(SystemExit):
        main(["run", str(spec_path), "--out", str(tmp_path / "out"), "--time-limit", "1d"])
    assert "--time-limit: '1d' is not a duration" in capsys.readouterr().err
    main(["run", str(spec_path), "--out", str(tmp_path / "out"), "--executor", "serial", "--time-limit", "0"])
    assert "0 runs finished (2 in the spec)" in capsys.readouterr().out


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


@pytest.mark.parametrize(
    "text, message",
    [
        ("name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT3]\nvariants: {}\n", "RT3"),
        ("name: x\nepisodes: 0\nseeds: [0]\ntrajectories: [RT1]\nvariants: {}\n", "episodes"),
        ("name: x\nepisodes: true\nseeds: [0]\ntrajectories: [RT1]\nvariants: {}\n", "episodes must be an integer"),
        (
            "name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nvariants: {a: {algo: sac, conf: zoo_configs/td3.yml}}\n",
            "algo",
        ),
        ("name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nvariants: {a: {algo: td3, conf: nope.yml}}\n", "nope.yml"),
        ("name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\n", "missing"),
        (
            "name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nvariants: {a: {algo: td3, conf: zoo_configs/td3.yml, episodes: 0}}\n",
            "'a': episodes",
        ),
        (
            "name: x\nepisodes: 1\nseeds: [0]\ntrajectories: [RT1]\nbaseline: b\nvariants: {a: {algo: td3, conf: zoo_configs/td3.yml}}\n",
            "baseline",
        ),
    ],
)
def test_bad_specs(tmp_path, text, message):
    path = tmp_path / "bad.yml"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        load_spec(path)


def test_a_spec_that_extends_another_runs_its_runs_further_and_the_first_report_keeps_its_episodes(tmp_path):
    out = tmp_path / "out"
    first = load_spec(write_spec(tmp_path, name="base", episodes=3, seeds="[0]", extra_variant=False, checkpoint_every=3))
    run_spec(first, out, executor="serial")
    before, seeds_before, (cfg,) = markdown_table(first, out), seeds_table(first, out), first.runs()
    best_before = best_eval_within(cfg, out)
    run_line = next(line for line in runs_table(first, out).splitlines() if line.startswith(f"| {cfg.name} |"))
    (tmp_path / "longer.yml").write_text("extends: base.yml\nepisodes: 6\n")
    longer = load_spec(tmp_path / "longer.yml")
    assert longer.name == "base" and longer.variants == first.variants and longer.env_kwargs == first.env_kwargs
    assert [c.name for c in longer.runs()] == [c.name for c in first.runs()] and longer.runs()[0].episodes == 6
    (result,) = run_spec(longer, out, executor="serial")  # the same folder, from the final checkpoint at 3
    assert result["episodes"] == 6 and result["resumes"] == 1
    assert len(read_rows(first.runs()[0].folder(out) / "episodes.csv")) == 6
    assert markdown_table(first, out) == before  # the first spec's table still reads episodes 1-3
    assert markdown_table(longer, out) != before
    folder = cfg.folder(out)
    with np.load(folder / "best_eval.npz") as data:  # as if the extension had evaluated better than ever, at 6
        np.savez(folder / "best_eval.npz", **{**dict(data), "eval_reward": 0.0, "episode": 6})
    assert best_before is not None and best_eval_within(cfg, out) == best_before  # evaluations 4 and 6 not counted
    assert seeds_table(first, out) == seeds_before  # best evaluations of episodes 1-3, from eval.csv
    now = next(line for line in runs_table(first, out).splitlines() if line.startswith(f"| {cfg.name} |"))
    assert now == run_line  # 3 episodes, finished, the wall time at 3, no resume within 3, the best evaluation
    assert "| 6 | yes |" in runs_table(longer, out)
    (folder / "done.json").unlink()  # as while the longer spec is still running: still finished for the first
    text = report(first, out, tmp_path / "figures")  # Fig. 8: the path of the best evaluation within 3 is not kept
    assert table_rows(first, out)[1] == [] and "Missing" not in text
    (tmp_path / "loop.yml").write_text("extends: loop.yml\n")
    with pytest.raises(ValueError, match="extends it back"):
        load_spec(tmp_path / "loop.yml")
    (tmp_path / "orphan.yml").write_text("extends: gone.yml\n")
    with pytest.raises(ValueError, match="does not exist"):
        load_spec(tmp_path / "orphan.yml")


def test_extra_seeds_add_a_seed_to_one_row_and_the_row_holds_it(tmp_path):
    base = write_spec(tmp_path, name="rows", episodes=3)
    base.write_text(base.read_text().replace("trajectories: [RT1]", "trajectories: [RT1, RT2]"))
    (tmp_path / "more.yml").write_text("extends: rows.yml\nextra_seeds: {RT2/mpqdpg-n2: [2]}\n")
    spec = load_spec(tmp_path / "more.yml")
    names = [c.name for c in spec.runs()]
    assert names == [*(c.name for c in load_spec(base).runs()), "RT2/mpqdpg-n2/seed_2"]  # after the row's own seeds
    out = tmp_path / "out"
    rewards = {("ddpg", 0): [-90, -60, -60], ("ddpg", 1): [-30, -20, -20], ("mpqdpg-n2", 0): [-90, -30, -30],
               ("mpqdpg-n2", 1): [-50], ("mpqdpg-n2", 2): [-70, -50, -10]}  # fmt: skip
    write_training_totals(spec, out, rewards)
    rows, missing = table_rows(spec, out)
    # RT2 n = 2 on seeds 0 and 2: R = [-80, -40, -20], window 2..3, R_av -30; DDPG R_av -40, on seed 0 -60
    assert rows[("RT2", "mpqdpg-n2")].seed_ids == (0, 2) and rows[("RT1", "mpqdpg-n2")].seed_ids == (0,)
    assert missing == ["RT1/mpqdpg-n2/seed_1: 1 of 3 episodes (not in the table)",
                       "RT2/mpqdpg-n2/seed_1: 1 of 3 episodes (not in the table)"]  # fmt: skip
    text = report(spec, out, tmp_path / "figures")
    assert text.startswith("# rows: 3 episodes, seeds [0, 1], RT2/mpqdpg-n2 also [2]\n")
    assert "| mpqdpg-n2 | 2 | 3 | -20.0 | -30.0 | 10.0 | 0.25 (0.50 on seed 0) |" in text
    assert "| RT2 | mpqdpg-n2 | 2 | -30.0 | -10.0 |" in text  # seed by seed
    assert load_spec(base).runs() == [c for c in spec.runs() if c.seed != 2]  # the base spec's rows unchanged
    for extra, message in [("{RT3/ddpg: [2]}", "not one of the spec's rows"), ("{RT2/ddpg: [1]}", "already has"),
                           ("{RT2/ddpg: [2, 2]}", "twice"), ("{RT2/ddpg: 2}", "list of integer seeds"),
                           ("[RT2/ddpg]", "must map")]:  # fmt: skip
        (tmp_path / "bad.yml").write_text(f"extends: rows.yml\nextra_seeds: {extra}\n")
        with pytest.raises(ValueError, match=message):
            load_spec(tmp_path / "bad.yml")


def test_published_specs_load():
    publish, carried = load_spec(REPO / "experiments" / "publish.yml"), load_spec(REPO / "experiments" / "publish_1500.yml")
    assert carried.name == publish.name and carried.variants == publish.variants and carried.episodes == 1500
    added = {c.name for c in carried.runs()} - {c.name for c in publish.runs()}
    assert added == {"RT2/ddpg/seed_3", "RT2/mpqdpg-n2/seed_3"}  # in place of the two that cannot go on
    # publish_2000.yml restates three variants: each of its runs must be publish_1500.yml's run, only longer
    longer = {c.name: c for c in load_spec(REPO / "experiments" / "publish_2000.yml").runs()}
    before = {c.name: c for c in carried.runs()}
    assert {n for n, c in longer.items() if c.episodes == 2000} == {
        f"{rt}/{v}/seed_{k}" for rt, v, seeds in [("RT1", "mpqdpg-n4", [0, 1, 2]), ("RT2", "mpqdpg-n4", [0, 1, 2]),
                                                  ("RT2", "mpqdpg-n2", [0, 1, 2, 3])] for k in seeds}  # fmt: skip
    for name, cfg in longer.items():
        assert dataclasses.replace(cfg, episodes=before[name].episodes) == before[name], name
    # publish_2500.yml: RT2 only, n = 4 to 2500, DDPG and n = 2 at publish_2000.yml's lengths
    longest = {c.name: c for c in load_spec(REPO / "experiments" / "publish_2500.yml").runs()}
    assert {n for n, c in longest.items() if c.episodes == 2500} == {f"RT2/mpqdpg-n4/seed_{k}" for k in (0, 1, 2)}
    for name, cfg in longest.items():
        assert name.startswith("RT2/")
        expected = longer[name] if cfg.episodes != 2500 else dataclasses.replace(longer[name], episodes=2500)
        assert cfg == expected, name
    assert {n for n in longer if n.startswith("RT2/")} == set(longest)
    for name in ("paper.yml", "publish.yml", "pilot.yml", "learns_better.yml", "tracking.yml"):
        spec = load_spec(REPO / "experiments" / name)
        assert spec.runs()
    paper = load_spec(REPO / "experiments" / "paper.yml")
    assert paper.episodes == 1500 and len(paper.seeds) == 5 and set(paper.trajectories) == {"RT1", "RT2"}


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


def test_the_best_agent_exports_loads_and_replays(tmp_path, capsys):
    from sb3_mpqdpg import MPQDPG
    from sb3_mpqdpg import demo, evaluate
    from sb3_mpqdpg.experiments import export_agent
    from sb3_mpqdpg.experiments.export import find_agents
    from sb3_mpqdpg.zoo import main as zoo

    spec = load_spec(write_spec(tmp_path, name="agents", episodes=4, seeds="[0, 1]"))
    out = tmp_path / "out"
    run_spec(spec, out, executor="serial")
    bests = {}
    for cfg in spec.runs():
        if cfg.variant == "mpqdpg-n2":
            with np.load(cfg.folder(out) / "best_eval.npz") as data:
                bests[cfg.seed] = float(data["eval_reward"])
    agents = tmp_path / "trained_agents"
    path = export_agent(spec, out, "mpqdpg-n2", "RT1", agents)
    assert path == agents / "mpqdpg" / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip"
    assert find_agents(agents) == find_agents(agents, "RemusTracking-RT1-v0") == [path]
    assert find_agents(agents, "RemusTracking-RT2-v0") == []
    source = yaml.safe_load((path.parent / "source.yml").read_text())
    assert source["eval_reward"] == max(bests.values()) and source["seed"] == max(bests, key=bests.get)
    replay = demo.main(["--replay", "--agents", str(agents), "--out", str(tmp_path / "replay")])
    assert source["fixed_start_replay"]["total_reward"] == pytest.approx(replay["total_reward"], abs=1e-3)
    assert "mpqdpg/RemusTracking-RT1-v0_1/RemusTracking-RT1-v0.zip" in (agents / "README.md").read_text()
    # the exported agent acts as the best evaluated model did, and is smaller (no optimizer moments)
    best_path = out / "RT1" / "mpqdpg-n2" / f"seed_{source['seed']}" / "best_model.zip"
    best = MPQDPG.load(best_path, device="cpu")
    agent = MPQDPG.load(path, device="cpu")
    obs = np.random.default_rng(0).uniform(-1, 1, size=(16, agent.observation_space.shape[0])).astype(np.float32)
    np.testing.assert_array_equal(agent.predict(obs, deterministic=True)[0], best.predict(obs, deterministic=True)[0])
    assert path.stat().st_size < best_path.stat().st_size
    # replayable with the evaluation CLI, the zoo's enjoy (env_kwargs from args.yml) and the demo
    evaluate.main([f"mpq-agent={path}", "--env", "RemusTracking-RT1-v0", "--episodes", "1", "--out", str(tmp_path / "eval")])
    assert "mpq-agent" in capsys.readouterr().out
    zoo(["enjoy", "--algo", "mpqdpg", "--env", "RemusTracking-RT1-v0", "-f", str(agents), "--exp-id", "1",
         "--no-render", "-n", "60"])  # fmt: skip
    summary = demo.main(["--replay", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert (tmp_path / "demo" / "replay_RT1.png").exists() and np.isfinite(summary["total_reward"])
    assert "replaying" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="no published mpqdpg agent"):
        demo.main(["--replay", "--trajectory", "RT2", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    with pytest.raises(ValueError, match="not in spec"):
        export_agent(spec, out, "td3", "RT1", agents)
    # an agent kept beside the published one: its own experiment id, in the index, not replayed by the demo
    kept = export_agent(spec, out, "mpqdpg-n2", "RT1", agents, exp_id=2)
    assert kept == agents / "mpqdpg" / "RemusTracking-RT1-v0_2" / "RemusTracking-RT1-v0.zip"
    assert find_agents(agents, "RemusTracking-RT1-v0") == [path]
    assert find_agents(agents, exp_id=None) == [path, kept]
    assert "RemusTracking-RT1-v0_2/RemusTracking-RT1-v0.zip" in (agents / "README.md").read_text()
    with pytest.raises(ValueError, match="exp_id"):
        export_agent(spec, out, "mpqdpg-n2", "RT1", agents, exp_id=0)
    # the baseline's agent beside it: the demo still replays MPQ-DPG's unless asked for the baseline's
    baseline = export_agent(spec, out, "ddpg", "RT1", agents)
    assert baseline == agents / "ddpg_paper" / "RemusTracking-RT1-v0_1" / "RemusTracking-RT1-v0.zip"
    assert find_agents(agents, "RemusTracking-RT1-v0") == [baseline, path]
    assert find_agents(agents, "RemusTracking-RT1-v0", algo="mpqdpg") == [path]
    capsys.readouterr()
    demo.main(["--replay", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert f"replaying {path} (published agent)" in capsys.readouterr().out
    demo.main(["--replay", "--algo", "ddpg_paper", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert f"replaying {baseline}" in capsys.readouterr().out
    demo.main(["--replay", "--exp-id", "2", "--agents", str(agents), "--out", str(tmp_path / "demo")])
    assert f"replaying {kept} (agent kept beside the published one, experiment id 2)" in capsys.readouterr().out  # on request
    with pytest.raises(SystemExit, match=r"no kept ddpg_paper agent .* experiment id 2"):
        demo.main(
            ["--replay", "--algo", "ddpg_paper", "--exp-id", "2", "--agents", str(agents), "--out", str(tmp_path / "demo")]
        )


def test_trend_ratio_reads_flat_improving_and_worse_curves():
    from sb3_mpqdpg.experiments.report import trend_ratio, trend_word

    # 100 episodes (each value 10 times): fifths of 20; cost medians of episodes 61-80 and 81-100
    improving = -np.repeat([100, 90, 80, 70, 60, 50, 40, 40, 20, 20.0], 10)
    assert trend_ratio(improving) == pytest.approx(20 / 40) and trend_word(trend_ratio(improving)) == "still improving"
    flat = -np.repeat([900, 500, 300, 200, 110, 100, 100, 90, 95, 105.0], 10)
    assert trend_ratio(flat) == pytest.approx(100 / 95) and trend_word(trend_ratio(flat)) == "flattened"
    worse = -np.repeat([5, 5, 5, 5, 5, 5, 10, 10, 30, 30.0], 10)
    assert trend_word(trend_ratio(worse)) == "getting worse"
    assert trend_ratio(-np.ones(49)) is None and trend_ratio(-np.ones(50)) == 1.0 and trend_word(None) == "too short"


def test_only_selects_runs_by_name(tmp_path):
    from sb3_mpqdpg.experiments.scheduling import select_runs

    spec = load_spec(REPO / "experiments" / "publish.yml")
    assert len(select_runs(spec)) == len(spec.runs()) == 27
    picked = select_runs(spec, ["RT2/mpqdpg-n?/seed_0"])
    assert [r.name for r in picked] == [f"RT2/mpqdpg-n{n}/seed_0" for n in (2, 4, 3, 5, 6)]  # the spec's order
    assert [r.name for r in select_runs(spec, ["RT1/mpqdpg-n2-random/*", "RT2/ddpg/seed_2"])] == [  # the patterns' order
        "RT1/mpqdpg-n2-random/seed_0",
        "RT1/mpqdpg-n2-random/seed_1",
        "RT1/mpqdpg-n2-random/seed_2",
        "RT2/ddpg/seed_2",
    ]
    assert [r.name for r in select_runs(spec, ["RT2/ddpg/seed_2", "RT2/ddpg/*"])] == [  # each run once, with its first
        "RT2/ddpg/seed_2",
        "RT2/ddpg/seed_0",
        "RT2/ddpg/seed_1",
    ]
    with pytest.raises(ValueError, match="matches none"):
        select_runs(spec, ["RT3/*"])


def test_policy_only_save_is_smaller_replays_the_same_and_leaves_the_model_as_it_was(tmp_path):
    import torch as th

    from sb3_mpqdpg import MPQDPG
    from sb3_mpqdpg.common.saving import save_policy_only

    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", policy_kwargs={"net_arch": [32, 32]}, learning_starts=20, seed=0)
    model.learn(40)
    moments = [{k: v.clone() for k, v in s.items()} for opt in model.policy.actor_optimizers for s in opt.state.values()]
    save_policy_only(model, tmp_path / "policy.zip")
    model.save(tmp_path / "full.zip")
    assert (tmp_path / "policy.zip").stat().st_size < 0.6 * (tmp_path / "full.zip").stat().st_size
    after = [s for opt in model.policy.actor_optimizers for s in opt.state.values()]
    assert len(after) == len(moments) and all(th.equal(a[k], b[k]) for a, b in zip(after, moments, strict=True) for k in b)
    obs = np.random.default_rng(0).uniform(-5, 5, size=(16, model.observation_space.shape[0])).astype(np.float32)
    loaded = MPQDPG.load(tmp_path / "policy.zip", device="cpu")
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])


def test_snapshots_are_kept_every_k_episodes_and_retaken_after_a_resume(tmp_path, capsys):
    import gymnasium as gym

    from sb3_mpqdpg import diagnostics
    from sb3_mpqdpg.baselines import PaperDDPG
    from sb3_mpqdpg.evaluation import run_episode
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
            expected, got = (read_rows(cfg.folder(o) / name) for o in (whole, cut))
            for row in expected + got:
                row.pop("wall_time", None)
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
        expected, got = (read_rows(cfg.folder(o) / name) for o in (whole, cut))
        for row in expected + got:
            row.pop("wall_time", None)
        assert got == expected and len(got) == {"episodes.csv": 6, "eval.csv": 3}[name], name


def test_the_snapshot_reading_cache_keeps_rows_of_snapshots_gone_and_rereads_newer_ones(tmp_path):
    from sb3_mpqdpg import diagnostics

    path = write_spec(tmp_path, name="cache", episodes=4, seeds="[0]", extra_variant=False, checkpoint_every=2)
    path.write_text(path.read_text().replace("eval_episodes: 1\n", "eval_episodes: 1\nsnapshot_every: 2\n"))
    (cfg,) = load_spec(path).runs()
    out = tmp_path / "out"
    run_spec(load_spec(path), out, executor="serial")
    folder = cfg.folder(out)
    snapshots, cache = folder / "snapshots", folder / "snapshots" / "saturation.md"

    def rows(table):
        return {int(line.split("|")[1]): line for line in table.splitlines() if line[:3] in ("| 2", "| 4", "| 8")}

    full = diagnostics.over_training(folder, samples=10, update_cache=True)
    assert cache.read_text() == full + "\n" and sorted(rows(full)) == [2, 4]
    spare = tmp_path / "episode_2.zip"
    spare.write_bytes((snapshots / "episode_00002.zip").read_bytes())
    (snapshots / "episode_00002.zip").unlink()  # carried to another machine without it, say
    assert sorted(rows(diagnostics.over_training(folder, samples=10))) == [4]
    assert diagnostics.over_training(folder, samples=10, update_cache=True) == full  # its row kept
    cache.write_text(cache.read_text() + "| 8 | 0/0 | [-0.10, +0.10] |\n")  # read before a crash lost episode 8
    assert diagnostics.over_training(folder, samples=10, update_cache=True) == full  # past the checkpoint: dropped

    (snapshots / "episode_00004.zip").write_bytes(spare.read_bytes())  # episode 4 taken again (another policy)
    later = cache.stat().st_mtime + 10
    os.utime(snapshots / "episode_00004.zip", (later, later))
    again = rows(diagnostics.over_training(folder, samples=10, update_cache=True))
    assert again[2] == rows(full)[2] and again[4] == rows(full)[2].replace("| 2 |", "| 4 |", 1)
    with pytest.raises(ValueError, match="fixed start only"):
        diagnostics.over_training(folder, start=None, update_cache=True)


def _clone_without_models(folder):
    """What a clone of a results folder has of a run: its rows and state.json, not the large files."""
    for name in ("model.zip", "replay_buffer.pkl", "random_state.pkl"):
        (folder / "checkpoint" / name).unlink()
    for path in [folder / "best_model.zip", folder / "model.zip", *(folder / "snapshots").glob("*.zip")]:
        path.unlink(missing_ok=True)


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
        expected = read_rows(cfg6.folder(whole) / name)
        for row in expected + rows[name]:
            row.pop("wall_time", None)
        assert rows[name] == expected, name  # the extension is an uninterrupted run's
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
    from sb3_mpqdpg.evaluation import run_episode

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
