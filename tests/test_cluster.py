"""A sweep on a real Ray cluster started with Ray's own CLI (a head and a second node, one CPU each, as separate
processes on this machine) finishes on both nodes and survives the second node's death."""

import json
import os
import signal
import subprocess
import sys
import time
from types import SimpleNamespace

import pytest

from experiment_helpers import REPO, rows_but_wall_time, write_spec
from sb3_mpqdpg.experiments import load_spec, local_cluster, run_spec
from sb3_mpqdpg.experiments.local_cluster import RAY, LocalCluster, parent_of

pytestmark = pytest.mark.skipif(not RAY.exists(), reason="Ray's command line is not installed")


def test_a_sweep_on_a_two_node_cluster_survives_the_death_of_a_node(tmp_path):
    spec_path = write_spec(
        tmp_path, name="cluster", episodes=8, seeds="[0, 1]", extra_variant=False, checkpoint_every=2, steps=60
    )
    spec = load_spec(spec_path)
    out = tmp_path / "out"
    cluster = LocalCluster(nodes=2, cpus_per_node=1, env={"PYTHONPATH": str(REPO)})
    try:
        sweep = subprocess.Popen([sys.executable, "-m", "sb3_mpqdpg.experiments", "run", str(spec_path), "--out", str(out),
                                  "--address", cluster.address], cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)},
                                 start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)  # fmt: skip
        try:
            # both runs train at once, one on each node; find the second node's and kill the node under it
            deadline, on_node = time.time() + 240, None
            while time.time() < deadline and on_node is None:
                node = cluster.processes(1)
                for cfg in spec.runs():
                    state = cfg.folder(out) / "checkpoint" / "state.json"
                    if state.exists() and json.loads(state.read_text())["episodes"] >= 2:
                        pid = int((cfg.folder(out) / "run.lock").read_text())
                        if parent_of(pid) in node:
                            on_node = (cfg, pid)
                time.sleep(0.2)
            assert on_node is not None, "no run trained on the second node"
            cfg, worker = on_node
            cluster.kill(1, [worker])
            _, err = sweep.communicate(timeout=400)
        finally:
            if sweep.poll() is None:
                os.killpg(sweep.pid, signal.SIGKILL)
    finally:
        cluster.stop()
    assert sweep.returncode == 0, err[-3000:]
    assert json.loads((cfg.folder(out) / "done.json").read_text())["resumes"] == 1  # on the head, from its checkpoint
    whole = tmp_path / "whole"
    run_spec(spec, whole, executor="serial")
    for run in spec.runs():
        for name in ("episodes.csv", "eval.csv"):
            kept, uninterrupted = (rows_but_wall_time(run.folder(f) / name) for f in (out, whole))
            if name == "episodes.csv":
                assert [int(r["episode"]) for r in kept] == list(range(1, 9))  # each episode once
            assert kept == uninterrupted, (run.name, name)


def test_a_probe_that_hangs_is_tried_again_until_the_wait_for_the_cluster_ends(monkeypatch):
    """A probe of the cluster that hangs (a head still starting on a busy machine) does not end the wait for its
    CPUs: the next probe is tried, and only the wait's own deadline raises."""
    answers = []

    def run(args, **kwargs):
        answers.append(kwargs["timeout"])
        if len(answers) == 1:
            raise subprocess.TimeoutExpired(args, kwargs["timeout"])
        return subprocess.CompletedProcess(args, 0, stdout="2.0\n", stderr="")

    monkeypatch.setattr(local_cluster.subprocess, "run", run)
    cluster = SimpleNamespace(address="127.0.0.1:1", env={}, nodes=[])
    LocalCluster.wait_for_cpus(cluster, 2, timeout=30)
    assert len(answers) == 2 and all(0 < t <= 60 for t in answers)

    def hangs(args, **kwargs):
        raise subprocess.TimeoutExpired(args, kwargs["timeout"])

    monkeypatch.setattr(local_cluster.subprocess, "run", hangs)
    with pytest.raises(TimeoutError, match="did not reach 2 CPUs"):
        LocalCluster.wait_for_cpus(cluster, 2, timeout=0.5)


def test_a_node_that_cannot_start_is_reported_with_what_it_said_after_a_second_try(tmp_path, monkeypatch):
    """``ray start`` that exits at once (a port taken meanwhile, say) ends the wait at once, not at its timeout: the
    cluster is tried again on fresh ports, then the error says which node failed and what it printed."""
    tries = tmp_path / "tries"
    fake_ray = tmp_path / "ray"
    fake_ray.write_text(f"#!/bin/sh\necho try >> {tries}\necho 'Failed to start the GCS: port taken' >&2\nexit 1\n")
    fake_ray.chmod(0o755)
    monkeypatch.setattr(local_cluster, "RAY", fake_ray)
    # no Ray at the address: every probe answers at once that nothing is there
    monkeypatch.setattr(local_cluster.subprocess, "run", lambda args, **kwargs: subprocess.CompletedProcess(args, 1, "", "no"))
    with pytest.raises(RuntimeError, match=r"node 0 .* exited \(1\).*port taken"):
        LocalCluster(nodes=2, cpus_per_node=1)
    assert tries.read_text().split() == ["try"] * local_cluster.START_TRIES
