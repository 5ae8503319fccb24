"""Run a spec's runs: on Ray (this machine, or a cluster at ``address``) or one after another, with a progress bar.

A run that raises does not stop the others (:class:`RunsFailedError` names them at the end); a run another
process trains is skipped; the spec's runs not started by a time limit are left for the next ``run``.
"""

from __future__ import annotations

import fnmatch
import json
import os
import socket
import sys
import threading
import time
import traceback
from pathlib import Path
from typing import Any

from sb3_mpqdpg.experiments.folders import RunLockedError, episodes_written, is_finished
from sb3_mpqdpg.experiments.spec import RunConfig, Spec
from sb3_mpqdpg.experiments.training import run_one


class RunsFailedError(RuntimeError):
    """Raised by :func:`run_spec` after the spec's other runs went on: some runs raised an exception.

    ``failures`` maps each failed run's name to its error's one-line description (the traceback is
    in the run's ``error.log``); ``results`` holds the finished runs' summaries, as ``run_spec``
    would have returned them."""

    def __init__(self, failures: dict[str, str], results: list[dict[str, Any]]):
        self.failures = failures
        self.results = results
        names = ", ".join(failures)
        super().__init__(f"{len(failures)} run(s) failed: {names} (tracebacks in each run's error.log)")


def _run_unless_late(cfg: RunConfig, out: str | Path, deadline: float | None, rebuild: bool = False) -> dict[str, Any] | None:
    """:func:`run_one`, or ``None`` without starting where ``deadline`` has passed (a run queued on Ray)."""
    if deadline is not None and time.time() >= deadline:
        return None
    return run_one(cfg, out, deadline, rebuild)


#: how often Ray starts a run again whose worker or node died before it finished
TASK_RETRIES = 3
#: seconds a sweep waits for a CPU of a cluster busy with other work before it gives up
CPU_WAIT = 300.0


def check_reachable(address: str, timeout: float = 10.0) -> None:
    """``ValueError`` naming ``address`` unless something accepts a connection at it within ``timeout`` seconds
    (``"auto"`` and ``ray://`` addresses are Ray's to resolve)."""
    if address == "auto" or address.startswith("ray://"):
        return
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise ValueError(f"--address must be HOST:PORT (a Ray head's GCS address), 'auto' or ray://..., got {address!r}")
    try:
        socket.create_connection((host, int(port)), timeout=timeout).close()
    except OSError as exc:
        raise ValueError(f"no Ray cluster answers at {address!r} within {timeout:.0f} s ({exc}); start one with "
                         f"`ray start --head` and give the address it prints") from None  # fmt: skip


def write_error(folder: str | Path) -> str | None:
    """Why a file cannot be written and deleted in ``folder``; None where it can (the folder is not made:
    on a node without the shared file system it must not appear)."""
    try:
        path = Path(folder) / f".write-test-{os.getpid()}"
        path.write_text("")
        path.unlink()
    except OSError as exc:
        return f"{type(exc).__name__}: {exc}"
    return None


def check_writable(out: Path) -> Path:
    """``out``, made if missing, or ``ValueError`` naming it where runs cannot write there (on a cluster every
    node writes into it: a shared file system, docs/experiments.md)."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        why = f"{type(exc).__name__}: {exc}"
    else:
        why = write_error(out)
    if why:
        raise ValueError(f"the results folder {out} cannot be written: {why}")
    return out


def check_every_node_writes(out: Path, timeout: float = 60.0) -> None:
    """``ValueError`` naming the nodes of the Ray cluster (those with a CPU, where runs train) that cannot write
    into ``out``: a run's checkpoint must be where the node that goes on with it can read it."""
    import ray
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    remote = ray.remote(num_cpus=0)(write_error)  # runs beside busy CPUs
    nodes = [n for n in ray.nodes() if n["Alive"] and n["Resources"].get("CPU", 0) >= 1]
    refs = [remote.options(scheduling_strategy=NodeAffinitySchedulingStrategy(n["NodeID"], soft=False)).remote(str(out.resolve()))
            for n in nodes]  # fmt: skip
    try:
        answers = ray.get(refs, timeout=timeout)
    except ray.exceptions.GetTimeoutError:
        raise ValueError(f"the cluster's nodes did not say within {timeout:.0f} s whether they can write {out}") from None
    bad = {f"{n['NodeManagerAddress']} ({n['NodeID'][:8]})": why for n, why in zip(nodes, answers, strict=True) if why}
    if bad:
        raise ValueError(f"the results folder {out} cannot be written from every node of the cluster: {bad}; give all "
                         f"nodes one shared folder (--out on a shared file system)")  # fmt: skip


def select_runs(spec: Spec, only: list[str] | None = None) -> list[RunConfig]:
    """The spec's runs, or those whose name matches one of the shell patterns ``only``, in the
    patterns' order (a queue: the first pattern's runs first), the spec's order within a pattern."""
    runs = spec.runs()
    if not only:
        return runs
    chosen = []
    for pattern in only:
        chosen += [r for r in runs if fnmatch.fnmatchcase(r.name, pattern) and r not in chosen]
    if not chosen:
        raise ValueError(f"only={only!r} matches none of the runs of {spec.name!r} (e.g. {runs[0].name!r})")
    return chosen


def run_spec(spec: Spec, out: str | Path, address: str | None = None, num_cpus: int | None = None,  # noqa: C901 (one pass over the spec's runs)
             executor: str = "ray", only: list[str] | None = None, time_limit: float | None = None,
             rebuild: bool = False) -> list[dict[str, Any]]:  # fmt: skip
    """Run every run of ``spec`` not finished yet: on Ray (local by default, ``address`` for a cluster)
    or one after the other in this process (``executor="serial"``), and return the finished runs'
    summaries. A progress bar shows runs done and running, and the training episodes written out of
    the selected runs' episodes. ``only`` (shell patterns such as ``"RT2/*/seed_0"``) runs a part of the
    spec, started (on Ray: submitted) in the patterns' order; the report always covers the whole
    spec. Runs another process is training (``run.lock`` held) are skipped with a message and left
    out of the results. ``time_limit`` (seconds from now): runs still training then stop at their
    next checkpoint, runs not started by then do not start (each is named in a message); a later
    ``run`` goes on with them. A run that raises an exception does not stop the others: its
    traceback goes to its ``error.log`` and a message, and once every other run has ended
    :class:`RunsFailedError` names the failed runs (a later ``run`` resumes them from their last
    checkpoint, once the cause is mended). ``rebuild``: runs whose checkpoint lacks its model and
    replay buffer (a clone of the results) are trained again from episode 0 to rebuild it, checked
    row by row against the rows kept, instead of failing (:func:`run_one`)."""
    from tqdm import tqdm

    if time_limit is not None and not (isinstance(time_limit, (int, float)) and time_limit >= 0):
        raise ValueError(f"time_limit must be a number of seconds >= 0, got {time_limit!r}")
    deadline = None if time_limit is None else time.time() + time_limit
    out = check_writable(Path(out))
    runs = select_runs(spec, only)
    todo = [r for r in runs if not is_finished(r, out)]
    results = [json.loads((r.folder(out) / "done.json").read_text()) for r in runs if r not in todo]
    bar = tqdm(total=len(runs), initial=len(results), unit="run", desc=f"{spec.name}")

    def skip(cfg: RunConfig, error: RunLockedError) -> None:
        error = getattr(error, "cause", error)  # Ray's RayTaskError(RunLockedError) holds the task's own
        bar.write(f"skipped {cfg.name}: {error}", file=sys.stderr)
        bar.update(1)

    failures: dict[str, str] = {}

    def fail(cfg: RunConfig, error: BaseException) -> None:
        cause = getattr(error, "cause", None) or error  # Ray's RayTaskError holds the task's own ...
        text = str(error) if cause is not error else "".join(traceback.format_exception(error))  # ... and its traceback
        folder = cfg.folder(out)
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "error.log").write_text(text)
        failures[cfg.name] = f"{type(cause).__name__}: {cause}".splitlines()[0]
        bar.write(f"failed {cfg.name}: {failures[cfg.name]} (traceback in {folder / 'error.log'}); "
                  "the other runs go on", file=sys.stderr)  # fmt: skip
        bar.update(1)

    def collect(cfg: RunConfig, result: dict[str, Any] | None) -> None:
        if result is None:
            bar.write(f"not started {cfg.name}: the time limit has passed", file=sys.stderr)
        elif result.get("stopped"):
            rebuilding = f" (rebuilding its checkpoint of episode {result['rebuilding']})" if "rebuilding" in result else ""
            bar.write(f"stopped {cfg.name} at its checkpoint of episode {result['episodes']}{rebuilding} (time limit); "
                      "a later run resumes it", file=sys.stderr)  # fmt: skip
        else:
            (cfg.folder(out) / "error.log").unlink(missing_ok=True)
            results.append(result)
            bar.update(1)

    def finish() -> list[dict[str, Any]]:
        bar.close()
        if failures:
            raise RunsFailedError(failures, results)
        return results

    total_episodes = sum(cfg.episodes for cfg in runs)

    def show(running: str | int) -> None:
        bar.set_postfix(running=running, episodes=f"{episodes_written(runs, out)}/{total_episodes}")

    def tick(stop: threading.Event, name: str) -> None:
        while not stop.wait(5.0):
            show(name)

    if executor == "serial":
        for cfg in todo:
            if deadline is not None and time.time() >= deadline:  # not started: not shown as running
                collect(cfg, None)
                continue
            show(cfg.name)
            stop = threading.Event()  # the run trains in this thread: another one keeps the display moving
            ticker = threading.Thread(target=tick, args=(stop, cfg.name), daemon=True)
            ticker.start()
            try:
                collect(cfg, run_one(cfg, out, deadline, rebuild))  # not late: checked above
            except RunLockedError as error:
                skip(cfg, error)
            except Exception as error:  # one run's failure does not end the queue
                fail(cfg, error)
            finally:
                stop.set()
                ticker.join()
        show("none")
        return finish()
    if executor != "ray":
        raise ValueError(f"executor must be 'ray' or 'serial', got {executor!r}")
    import ray

    if not ray.is_initialized():
        if address:
            check_reachable(address)  # ray.init waits minutes for an address nobody answers at
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=num_cpus or os.cpu_count(), include_dashboard=False, log_to_driver=False)
    if ray.cluster_resources().get("CPU", 0) < 1:  # every run needs one: the tasks would wait forever
        raise ValueError(f"the Ray cluster {address or '(local)'} has no CPU to train a run on "
                         f"(its resources: {ray.cluster_resources()})")  # fmt: skip
    check_every_node_writes(out)
    if todo and ray.available_resources().get("CPU", 0) < 1:  # say so, wait a bounded time, never hang
        bar.write(f"no CPU of the cluster {address or '(local)'} is free now ({ray.cluster_resources().get('CPU', 0):g} in all, "
                  f"busy with other work): waiting up to {CPU_WAIT:.0f} s for one", file=sys.stderr)  # fmt: skip
        waited = time.time() + CPU_WAIT
        while ray.available_resources().get("CPU", 0) < 1:
            if time.time() >= waited:
                raise ValueError(f"no CPU of the Ray cluster {address or '(local)'} came free within {CPU_WAIT:.0f} s "
                                 "(all busy with other work); run again when one is")  # fmt: skip
            time.sleep(1.0)
    # a worker or node that dies (killed, out of memory, a node lost) is a system failure: Ray starts the task
    # again, and the run resumes from its last checkpoint; an exception the run raises is not retried
    remote = ray.remote(num_cpus=1, max_retries=TASK_RETRIES)(_run_unless_late)
    pending = {remote.remote(cfg, str(out.resolve()), deadline, rebuild): cfg for cfg in todo}
    while pending:
        show(len(pending))
        ready, _ = ray.wait(list(pending), num_returns=1, timeout=5.0)
        for ref in ready:
            cfg = pending.pop(ref)
            try:
                collect(cfg, ray.get(ref))
            except RunLockedError as error:  # Ray re-raises a task's exception as a subclass of its type
                skip(cfg, error)
            except Exception as error:
                fail(cfg, error)
    show(0)
    return finish()
