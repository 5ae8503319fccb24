"""A Ray cluster of several nodes on this machine, started with Ray's own command line (``ray start --block``, one
process group a node), for trying the runner's ``--address`` and for the tests and benchmarks that need a real
cluster. Each node has its own CPUs; stopping it kills its process group and the workers it started (Ray's workers
run in process groups of their own), nothing else::

    with LocalCluster(nodes=2, cpus_per_node=1) as cluster:
        run_spec(spec, out, address=cluster.address)
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RAY = Path(sys.executable).with_name("ray")
#: Tries at starting the whole cluster: a port taken between :func:`free_port` and ``ray start``, or a head too slow
#: to come up on a busy machine, gets a second try on fresh ports
START_TRIES = 2


def free_port() -> int:
    """A TCP port nobody listens at now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def parent_of(pid: int) -> int:
    """The parent process of ``pid`` (Linux)."""
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


def _pgid(pid: int) -> int | None:
    try:
        return os.getpgid(pid)
    except ProcessLookupError:
        return None


class LocalCluster:
    """A head and ``nodes - 1`` more nodes, ``cpus_per_node`` CPUs each, as separate process groups."""

    def __init__(self, nodes: int = 2, cpus_per_node: int = 1, env: dict[str, str] | None = None):
        if not RAY.exists():
            raise FileNotFoundError(f"Ray's command line is not installed beside {sys.executable}")
        if not (isinstance(nodes, int) and nodes >= 1 and isinstance(cpus_per_node, int) and cpus_per_node >= 1):
            raise ValueError(f"nodes and cpus_per_node must be integers >= 1, got {nodes!r} and {cpus_per_node!r}")
        self.env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0", **(env or {})}
        self.cpus_per_node = cpus_per_node
        for tries_left in reversed(range(START_TRIES)):
            self.temp = Path(tempfile.mkdtemp(prefix="ray", dir="/tmp"))  # short: Ray's socket paths must stay < 108
            self.port = free_port()
            self.address = f"127.0.0.1:{self.port}"
            self.nodes: list[subprocess.Popen] = []
            try:
                for i in range(nodes):
                    self._start(i)
                    self.wait_for_cpus((i + 1) * cpus_per_node)
                return
            except BaseException as exc:
                self.stop()
                if not tries_left or not isinstance(exc, (TimeoutError, RuntimeError)):  # else: a node did not come up
                    raise

    def _stderr(self, i: int) -> Path:
        return self.temp / f"node{i}.err"

    def _start(self, i: int) -> None:
        role = ["--head", "--port", str(self.port), "--include-dashboard", "false", "--temp-dir", str(self.temp)] if i == 0 \
            else ["--address", self.address]  # fmt: skip
        ports = ["--dashboard-agent-listen-port", str(free_port()),
                 "--min-worker-port", str(20000 + 1000 * i), "--max-worker-port", str(20999 + 1000 * i)]  # fmt: skip
        with open(self._stderr(i), "w") as stderr:  # what `ray start` says if it fails (the child keeps the file)
            self.nodes.append(subprocess.Popen(
                [str(RAY), "start", *role, *ports, "--num-cpus", str(self.cpus_per_node), "--block", "--disable-usage-stats"],
                env=self.env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=stderr))  # fmt: skip

    def wait_for_cpus(self, cpus: int, timeout: float = 120.0) -> None:
        """Until the cluster has ``cpus`` CPUs (its nodes have joined): ``RuntimeError`` with its stderr's end as soon
        as a node's ``ray start`` exits, ``TimeoutError`` with the last probe's answer when ``timeout`` runs out."""
        probe = f"import ray; ray.init(address={self.address!r}, log_to_driver=False); print(ray.cluster_resources().get('CPU', 0))"
        deadline, last = time.time() + timeout, "none answered"
        while time.time() < deadline:
            for i, node in enumerate(self.nodes):
                if node.poll() is not None:
                    said = self._stderr(i).read_text(errors="replace").strip()[-2000:]  # written from _start on
                    raise RuntimeError(f"node {i} of the cluster at {self.address} exited ({node.returncode}) before the "
                                       f"cluster had {cpus} CPUs: {said or 'it said nothing'}")  # fmt: skip
            try:
                done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                                      timeout=max(1.0, min(60.0, deadline - time.time())), env=self.env)  # fmt: skip
            except subprocess.TimeoutExpired:  # a probe that hangs (a head still starting on a busy machine): again
                last = "it hung"
                continue
            if done.returncode == 0 and done.stdout.split() and float(done.stdout.split()[-1]) >= cpus:
                return
            last = (done.stdout + done.stderr).strip()[-500:] or f"exit status {done.returncode}"
            time.sleep(1.0)
        raise TimeoutError(f"the cluster at {self.address} did not reach {cpus} CPUs within {timeout:.0f} s "
                           f"(the last probe: {last})")  # fmt: skip

    def processes(self, node: int) -> set[int]:
        """The processes of node ``node`` (0: the head) but its workers."""
        group = self.nodes[node].pid
        return {int(p.name) for p in Path("/proc").iterdir() if p.name.isdigit() and _pgid(int(p.name)) == group}

    def kill(self, node: int, workers: list[int] = ()) -> None:
        """``kill -9`` node ``node``'s processes, and ``workers`` (its workers' pids)."""
        for pid in workers:
            os.kill(pid, signal.SIGKILL)
        os.killpg(self.nodes[node].pid, signal.SIGKILL)

    def stop(self) -> None:
        for proc in reversed(self.nodes):
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait()
        for p in Path("/proc").iterdir():  # this cluster's workers only: their command lines name its temp dir
            try:
                if p.name.isdigit() and str(self.temp) in (p / "cmdline").read_text():
                    os.kill(int(p.name), signal.SIGKILL)
            except (OSError, ProcessLookupError):
                pass
        shutil.rmtree(self.temp, ignore_errors=True)

    def __enter__(self) -> LocalCluster:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()
