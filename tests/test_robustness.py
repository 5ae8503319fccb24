"""The robustness suite: every controller under every scenario, resumable, one table and one figure."""

import subprocess
import sys

import numpy as np
import pytest
import yaml

import sb3_mpqdpg.robustness as robustness
from sb3_mpqdpg.evaluate import env_kwargs_of, evaluate
from sb3_mpqdpg.robustness import read_rows, run_suite


def test_the_suite_tables_every_cell_and_resumes_without_running_a_cell_twice(tmp_path, monkeypatch):
    rows = run_suite(["los-pid", "rbf-nn"], "RemusTracking-RT1-v0", ["nominal", "current-0.5"], episodes=2, seed=0,
                     out=tmp_path, command="python -m sb3_mpqdpg.robustness ...")  # fmt: skip
    assert len(rows) == 2 * 2 * 2
    nominal = {r["seed"]: r["total_reward"] for r in rows if r["controller"] == "los-pid" and r["scenario"] == "nominal"}
    # the nominal cells are the plain evaluation's numbers
    plain = evaluate(["los-pid"], "RemusTracking-RT1-v0", 2, 0, out=None)["los-pid"]
    assert [nominal[0], nominal[1]] == [r.total_reward for r in plain]
    table = (tmp_path / "table.md").read_text()
    assert "| los-pid |" in table and "| rbf-nn |" in table and "current-0.5" in table and "python -m" in table
    assert (tmp_path / "robustness.png").stat().st_size > 10_000
    # a 0.5 m/s current costs LOS-PID (no integral action) more than still water
    assert robustness.ratio(rows, "los-pid", "current-0.5") > 1.5
    # a cell not run yet (a suite stopped part way) is marked in the table, not left out
    partial = [r for r in rows if not (r["controller"] == "rbf-nn" and r["scenario"] == "current-0.5")]
    text = robustness.write_table(
        partial, ["los-pid", "rbf-nn"], ["nominal", "current-0.5"], "X", tmp_path / "t.md", ""
    ).read_text()
    assert text.count("not run") == 2  # its mean and its ratio

    calls = []

    def counting(entries, env_id, starts, env_kwargs):
        calls.append((tuple(entries), env_kwargs))
        return real(entries, env_id, starts, env_kwargs)

    real = robustness.run_controllers
    monkeypatch.setattr(robustness, "run_controllers", counting)
    again = run_suite(["los-pid", "rbf-nn"], "RemusTracking-RT1-v0", ["nominal", "current-0.5"], episodes=2, seed=0,
                      out=tmp_path)  # fmt: skip
    assert calls == [] and again == rows
    # the table alone, from what is there: a scenario not run is marked, and nothing runs
    (tmp_path / "table.md").unlink()
    run_suite(["los-pid"], "RemusTracking-RT1-v0", ["nominal", "sensor-noise"], episodes=2, out=tmp_path, run=False)
    assert (
        calls == []
        and "| los-pid | -" in (tmp_path / "table.md").read_text()
        and "not run" in (tmp_path / "table.md").read_text()
    )
    # a new scenario runs only its own cells, and the file keeps the earlier ones
    run_suite(["los-pid", "rbf-nn"], "RemusTracking-RT1-v0", ["nominal", "current-0.5", "rudder-rate-20"], episodes=2,
              seed=0, out=tmp_path)  # fmt: skip
    assert [c[0] for c in calls] == [("los-pid",), ("rbf-nn",)]
    assert calls[0][1] == {"max_rudder_rate": pytest.approx(np.radians(20.0))}
    assert len(read_rows(tmp_path / "episodes.csv")) == 3 * 2 * 2


def test_a_results_file_that_holds_another_controller_under_the_same_name_is_refused(tmp_path):
    run_suite(["los-pid"], "RemusTracking-RT1-v0", ["nominal"], episodes=1, out=tmp_path)
    with pytest.raises(ValueError, match="use another --out"):
        run_suite(["los-pid=rbf-nn"], "RemusTracking-RT1-v0", ["nominal"], episodes=1, out=tmp_path)


@pytest.mark.parametrize(
    "args, message",
    [(["los-pid", "--scenarios", "storm"], "unknown scenario 'storm'"), (["los-pid", "--episodes", "0"], "episodes must be")],
)
def test_the_cli_names_what_is_wrong(tmp_path, args, message):
    proc = subprocess.run([sys.executable, "-m", "sb3_mpqdpg.robustness", *args, "--out", str(tmp_path)],
                          capture_output=True, text=True)  # fmt: skip
    assert proc.returncode == 2 and message in proc.stderr


def test_a_robust_agent_is_evaluated_without_the_disturbances_it_trained_under(tmp_path):
    (tmp_path / "agent.zip").write_bytes(b"")
    (tmp_path / "agent").mkdir()
    options = {"observation": "tracking", "reward": "log", "sensor_noise": {"x": 0.5}, "coefficient_uncertainty": 0.4,
               "current": {"speed": [0.0, 0.5]}, "max_rudder_rate": 0.3, "thrust_time_constant": 0.5}  # fmt: skip
    (tmp_path / "agent" / "args.yml").write_text(yaml.safe_dump({"env_kwargs": options}))
    assert env_kwargs_of(f"ddpg:{tmp_path / 'agent.zip'}") == {"observation": "tracking", "reward": "log"}


def test_two_suites_writing_one_folder_keep_each_others_cells(tmp_path):
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    jobs = [ctx.Process(target=run_suite, args=([entry], "RemusTracking-RT1-v0", ["nominal", "rudder-rate-20"], 1, 0, tmp_path))
            for entry in ("los-pid", "rbf-nn")]  # fmt: skip
    for job in jobs:
        job.start()
    for job in jobs:
        job.join()
        assert job.exitcode == 0
    rows = read_rows(tmp_path / "episodes.csv")
    assert sorted((r["controller"], r["scenario"]) for r in rows) == [
        ("los-pid", "nominal"), ("los-pid", "rudder-rate-20"), ("rbf-nn", "nominal"), ("rbf-nn", "rudder-rate-20")]  # fmt: skip
