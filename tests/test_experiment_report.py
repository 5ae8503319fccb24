"""The report's statistics (Table I, flattening, seeds, progress) against hand computations."""

import csv
import json
import os

import numpy as np
import pytest

from sb3_mpqdpg.experiments import load_spec, markdown_table, report, run_spec, table_rows
from sb3_mpqdpg.experiments.tables import PAPER_TABLE_I, runs_table, seeds_table

from experiment_helpers import write_spec, write_training_totals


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
    from sb3_mpqdpg.experiments.tables import came_down_at

    # costs 500, 50, 500, 50, 50, 50; trailing medians over 3: 500, 275, 500, 50, 50, 50
    assert came_down_at(np.array([-500, -50, -500, -50, -50, -50]), window=3, cost=100) == 4
    assert came_down_at(np.array([-50, -50, -500, -500]), window=3, cost=100) is None  # back up at the end
    assert came_down_at(np.array([-50, -60, -70]), window=3, cost=100) == 1
    assert came_down_at(np.array([-500, -50, -50]), window=1, cost=100) == 2


def test_progress_table_holds_the_median_cost_per_block_of_episodes(tmp_path):
    from sb3_mpqdpg.experiments.tables import progress_table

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


def test_trend_ratio_reads_flat_improving_and_worse_curves():
    from sb3_mpqdpg.experiments.tables import trend_ratio, trend_word

    # 100 episodes (each value 10 times): fifths of 20; cost medians of episodes 61-80 and 81-100
    improving = -np.repeat([100, 90, 80, 70, 60, 50, 40, 40, 20, 20.0], 10)
    assert trend_ratio(improving) == pytest.approx(20 / 40) and trend_word(trend_ratio(improving)) == "still improving"
    flat = -np.repeat([900, 500, 300, 200, 110, 100, 100, 90, 95, 105.0], 10)
    assert trend_ratio(flat) == pytest.approx(100 / 95) and trend_word(trend_ratio(flat)) == "flattened"
    worse = -np.repeat([5, 5, 5, 5, 5, 5, 10, 10, 30, 30.0], 10)
    assert trend_word(trend_ratio(worse)) == "getting worse"
    assert trend_ratio(-np.ones(49)) is None and trend_ratio(-np.ones(50)) == 1.0 and trend_word(None) == "too short"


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
