"""The tracking goal's table: each run's median evaluation over a window against the controllers' means."""

import csv

import pytest

from sb3_mpqdpg.experiments import load_spec
from sb3_mpqdpg.experiments.goal import controller_means, goal_report, goal_rows

SPEC = """name: goal
episodes: 150
seeds: [0, 1]
trajectories: [RT1]
eval_every: 10
eval_episodes: 20
eval_seed: 0
variants:
  a: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml}
  b: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, trajectories: [RT2], seeds: [0]}
"""


def _write(path, header, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


@pytest.fixture
def made(tmp_path):
    spec_file = tmp_path / "goal.yml"
    spec_file.write_text(SPEC)
    controllers = tmp_path / "controllers"
    _write(controllers / "controllers_RT1" / "summary.csv", ["controller", "episode", "total_reward"],
           [["los-pid", 0, -100.0], ["los-pid", 1, -300.0], ["nmpc", 0, -150.0], ["nmpc", 1, -150.0]])  # fmt: skip
    _write(
        controllers / "controllers_RT2" / "summary.csv", ["controller", "episode", "total_reward"], [["los-pid", 0, -600.0]]
    )
    out = tmp_path / "out"
    header = ["episode", "timesteps", "eval_reward", "eval_rms_error"]
    # seed 0: median of 100..150 is -190 (better than LOS-PID's -200, not NMPC's -150); one lucky -50 at 90
    _write(out / "RT1/a/seed_0/eval.csv", header,
           [[90, 0, -50.0, 0]] + [[e, 0, r, 0] for e, r in zip(range(100, 151, 10), [-500, -190, -180, -190, -185, -900], strict=True)])  # fmt: skip
    # seed 1: evaluated only to 60, before the window
    _write(out / "RT1/a/seed_1/eval.csv", header, [[e, 0, -1000.0 + e, 0] for e in range(10, 61, 10)])
    # a variant of its own trajectory, RT2
    _write(out / "RT2/b/seed_0/eval.csv", header, [[e, 0, -500.0, 0] for e in range(100, 151, 10)])
    # seed 1's live actors beside its weight average (actor_averaging)
    _write(out / "RT1/a/seed_1/eval_live.csv", header, [[e, 0, -2000.0, 0] for e in range(10, 61, 10)])
    return load_spec(spec_file), out, controllers


def test_controller_means_are_read_from_the_table(made):
    _, _, controllers = made
    assert controller_means("RT1", controllers) == {"los-pid": -200.0, "nmpc": -150.0}
    assert controller_means("RT2", controllers) == {"los-pid": -600.0}
    with pytest.raises(ValueError, match="controllers_RT3"):
        controller_means("RT3", controllers)


def test_the_goal_is_the_median_over_the_window_not_the_best_evaluation(made):
    spec, out, controllers = made
    first, second, live, rt2 = goal_rows(spec, out, (100, 150), controllers)
    assert rt2.run == "RT2/b/seed_0" and rt2.met and rt2.los_pid == -600.0 and rt2.nmpc is None
    assert live.run == "RT1/a/seed_1 (live actors)" and live.best == -2000.0 and live.episodes == 60
    assert (first.median, first.in_window, first.best, first.best_episode, first.last) == (-190.0, 6, -50.0, 90, -900.0)
    assert first.met and not first.beats_nmpc and first.ratio == pytest.approx(0.95)
    assert second.median is None and not second.met and second.episodes == 60
    # a window that starts earlier takes the lucky one in, and still reads the median
    assert goal_rows(spec, out, (90, 100), controllers)[0].median == pytest.approx(-275.0)


def test_goal_report_shows_every_seed_and_needs_the_controllers_starts(made, tmp_path):
    spec, out, controllers = made
    text = goal_report(spec, out, tmp_path / "figures", controllers=controllers)
    assert "| RT1/a/seed_0 | 150 | -190.0 (6) | 0.95 | yes | no | -50.0 (90) | -900.0 |" in text
    assert "| RT1/a/seed_1 | 60 | - (0) | - | - | - |" in text
    assert (tmp_path / "figures" / "goal.png").stat().st_size > 10_000
    assert "RT2: los-pid -600.0" in text
    spec.eval_seed = None
    with pytest.raises(ValueError, match="eval_seed"):
        goal_report(spec, out, controllers=controllers)


def test_a_generalist_is_judged_on_each_trajectory_against_that_trajectorys_controllers(made, tmp_path):
    _, out, controllers = made
    spec_file = tmp_path / "general.yml"
    spec_file.write_text(SPEC.replace("trajectories: [RT1]", "trajectories: [Random]", 1).replace(
        "  b: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, trajectories: [RT2], seeds: [0]}\n",
        "  g: {algo: mpqdpg, conf: zoo_configs/mpqdpg.yml, seeds: [0], eval_trajectories: [RT1, RT2]}\n"))  # fmt: skip
    spec = load_spec(spec_file)
    spec.variants.pop("a")
    header = ["episode", "timesteps", "eval_reward", "eval_rms_error"]
    _write(
        controllers / "controllers_Random" / "summary.csv", ["controller", "episode", "total_reward"], [["los-pid", 0, -50.0]]
    )
    _write(out / "Random/g/seed_0/eval.csv", header, [[e, 0, -40.0, 0] for e in range(100, 151, 10)])
    _write(out / "Random/g/seed_0/eval_RT1.csv", header, [[e, 0, -250.0, 0] for e in range(100, 151, 10)])
    _write(out / "Random/g/seed_0/eval_RT2.csv", header, [[e, 0, -550.0, 0] for e in range(100, 151, 10)])
    own, rt1, rt2 = goal_rows(spec, out, (100, 150), controllers)
    assert (own.run, own.trajectory, own.los_pid, own.met) == ("Random/g/seed_0", "Random", -50.0, True)
    assert (rt1.run, rt1.trajectory, rt1.los_pid, rt1.met, rt1.nmpc) == (
        "Random/g/seed_0 on RT1",
        "RT1",
        -200.0,
        False,
        -150.0,
    )
    assert (rt2.run, rt2.trajectory, rt2.los_pid, rt2.met) == ("Random/g/seed_0 on RT2", "RT2", -600.0, True)
    text = goal_report(spec, out, tmp_path / "figures", controllers=controllers)
    assert "| Random/g/seed_0 on RT1 | 150 | -250.0 (6) | 1.25 | no |" in text
    # references of its own (tighter curves): the default references' controllers are not its baseline there
    spec.variants["g"]["env_kwargs"] = {"random_radius_law": "curvature"}
    own, rt1, _ = goal_rows(spec, out, (100, 150), controllers)
    assert (own.los_pid, own.ratio, own.met, own.median) == (None, None, False, -40.0)
    assert (rt1.los_pid, rt1.ratio) == (-200.0, 1.25)  # RT1 is RT1 whatever it trained on
    assert "| Random/g/seed_0 | 150 | -40.0 (6) | - | - | - |" in goal_report(spec, out, controllers=controllers)
