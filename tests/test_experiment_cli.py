"""``python -m sb3_mpqdpg.experiments``: its arguments and its commands."""

import pytest


from experiment_helpers import write_spec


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


def test_results_writes_every_specs_report_and_goal_page_and_skips_specs_without_runs(tmp_path):
    from sb3_mpqdpg.experiments import load_spec, run_spec
    from sb3_mpqdpg.experiments.pages import write_results_pages

    specs, docs = tmp_path / "specs", tmp_path / "docs"
    specs.mkdir()
    (docs / "results").mkdir(parents=True)
    ran = write_spec(specs, name="ran", episodes=2, seeds="[0]", extra_variant=False)
    ran.write_text(ran.read_text().replace("eval_episodes: 1", "eval_episodes: 20\neval_seed: 0"))
    write_spec(specs, name="never", episodes=2, seeds="[0]")  # no run of it: no page
    run_spec(load_spec(ran), specs / "results" / "ran", executor="serial")
    pages = write_results_pages(specs, docs=docs)
    assert sorted(p.name for p in pages) == ["ran_goal.md", "ran_report.md", "snapshots.md"]
    assert "| ddpg | 1 | 2 |" in (docs / "results" / "ran_report.md").read_text()
    assert "| RT1/ddpg/seed_0 | 2 |" in (docs / "results" / "ran_goal.md").read_text()
    assert (docs / "figures" / "ran" / "goal.png").exists()
