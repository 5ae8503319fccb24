"""``python -m sb3_mpqdpg.experiments {run,report,goal,export} SPEC [--out DIR] [--address ADDR]``, and ``results``.

    python -m sb3_mpqdpg.experiments run experiments/publish.yml            # on this machine, one run per core
    python -m sb3_mpqdpg.experiments run experiments/publish.yml --address auto   # on an existing Ray cluster
    python -m sb3_mpqdpg.experiments run experiments/publish.yml --only 'RT2/*/seed_0'   # a part first
    python -m sb3_mpqdpg.experiments run experiments/publish.yml --time-limit 2h30m   # then stop at checkpoints
    python -m sb3_mpqdpg.experiments report experiments/publish.yml
    python -m sb3_mpqdpg.experiments goal experiments/tracking.yml --figures docs/figures/tracking   # against LOS-PID
    python -m sb3_mpqdpg.experiments export experiments/publish.yml --variant mpqdpg-n4 --trajectory RT1
    python -m sb3_mpqdpg.experiments results   # make results: every spec's report and goal page in docs/results/

``export`` writes the best-evaluated model of a variant (over its seeds, or of ``--seed K``) to ``--to`` (default
``trained_agents``) in rl_zoo3's layout; ``--model final`` the model a finished run ended with instead (see
``sb3_mpqdpg.experiments.export``).

Results go to ``--out`` (default ``results/<spec name>`` beside the spec: ``experiments/results/publish``
for ``experiments/publish.yml``). Git keeps a run's CSVs, evaluations and summaries there (so its numbers
survive a new machine, see ``experiments/results/.gitignore``), not its models or replay buffer.
A second ``run`` skips finished runs and resumes the others.
A run that fails does not stop the others; ``run`` then exits with status 1, naming it.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

from sb3_mpqdpg.experiments.export import MODELS as EXPORT_MODELS, export_agent
from sb3_mpqdpg.experiments.goal import goal_report
from sb3_mpqdpg.experiments.pages import write_results_pages
from sb3_mpqdpg.experiments.report import report
from sb3_mpqdpg.experiments.scheduling import RunsFailedError, run_spec
from sb3_mpqdpg.experiments.spec import REPO_ROOT, load_spec


def default_out(spec_path: str | Path, name: str) -> Path:
    """``results/<name>`` in the spec file's folder."""
    return Path(spec_path).parent / "results" / name


def parse_duration(text: str) -> float:
    """Seconds in ``"5400"``, ``"5400s"``, ``"90m"``, ``"2h30m"`` or ``"1.5h"``."""
    match = re.fullmatch(r"(?:(\d+(?:\.\d*)?)h)?(?:(\d+(?:\.\d*)?)m)?(?:(\d+(?:\.\d*)?)s?)?", text.strip())
    if not text.strip() or match is None:
        raise ValueError(f"--time-limit: {text!r} is not a duration such as 5400, 90m, 2h30m or 1.5h")
    hours, minutes, seconds = (float(g) if g else 0.0 for g in match.groups())
    return 3600 * hours + 60 * minutes + seconds


def parse_window(text: str) -> tuple[int, int]:
    """``"100-150"`` to ``(100, 150)`` (goal's --window)."""
    try:
        first, last = (int(x) for x in text.split("-"))
    except ValueError:
        first, last = -1, -1
    if not 0 <= first <= last:
        raise ValueError(f"--window must be FIRST-LAST episodes with 0 <= FIRST <= LAST, got {text!r}")
    return first, last


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("command", choices=["run", "report", "goal", "export", "results"])
    parser.add_argument("spec", nargs="?", help="the spec file (results: the folder of specs, default experiments/)")
    parser.add_argument("--out", default=None, help="results folder (default results/<name> beside the spec)")
    parser.add_argument("--address", default=None, help="address of an existing Ray cluster ('auto' to find it)")
    parser.add_argument("--num-cpus", type=int, default=None, help="runs at once on this machine (default: cores)")
    parser.add_argument(
        "--executor", choices=["ray", "serial"], default="ray", help="'serial': no Ray, one run after the other"
    )
    parser.add_argument("--figures", default=None, help="where report writes its figures (default OUT/figures)")
    parser.add_argument("--only", action="append", default=None, metavar="PATTERN",
                        help="run: only the runs named like PATTERN (TRAJECTORY/VARIANT/seed_K, shell wildcards; repeatable: "
                        "the first pattern's runs start first)")  # fmt: skip
    parser.add_argument("--time-limit", default=None, metavar="DURATION",
                        help="run: stop each run at its first checkpoint after DURATION (5400, 90m, 2h30m) and "
                        "start no run after it; a later run resumes them")  # fmt: skip
    parser.add_argument("--rebuild-checkpoints", action="store_true",
                        help="run: train runs whose checkpoint lacks its model and replay buffer (a clone) again from "
                             "episode 0 beside their rows, checked against them, instead of failing")  # fmt: skip
    parser.add_argument(
        "--window",
        default="100-150",
        metavar="FIRST-LAST",
        help="goal: the episodes whose evaluations' median is held against LOS-PID (default 100-150)",
    )
    parser.add_argument("--episodes", type=int, default=None, metavar="E",
                        help="report: read every row to at most E episodes (the spec at a shorter budget)")  # fmt: skip
    parser.add_argument("--variant", default=None, help="export: the variant whose best agent to write")
    parser.add_argument("--trajectory", default=None, help="export: RT1 or RT2")
    parser.add_argument("--to", default="trained_agents", help="export: the agents folder (default trained_agents)")
    parser.add_argument("--exp-id", type=int, default=1,
                        help="export: the zoo's experiment id (default 1: the env's published agent, which the demo replays)")  # fmt: skip
    parser.add_argument("--model", choices=list(EXPORT_MODELS), default="best",
                        help="export: 'best' (default) the best-evaluated model of any seed; 'final' the model a finished "
                             "run ended with, of the seed whose last evaluation is best")  # fmt: skip
    parser.add_argument("--seed", type=int, default=None, help="export: only this seed's run")
    args = parser.parse_args(argv)
    if args.command == "results":  # every generated page of docs/results (make results)
        specs = Path(args.spec) if args.spec else REPO_ROOT / "experiments"
        for page in write_results_pages(specs, Path(args.out) if args.out else None):
            print(f"wrote {page}")
        return
    if args.spec is None:
        parser.error(f"{args.command} needs a spec file")
    if args.command == "export" and (args.variant is None or args.trajectory is None):
        parser.error("export needs --variant and --trajectory")
    try:
        spec = load_spec(args.spec)
    except ValueError as exc:
        parser.error(str(exc))
    out = Path(args.out) if args.out else default_out(args.spec, spec.name)
    if args.command == "run":
        try:
            time_limit = None if args.time_limit is None else parse_duration(args.time_limit)
            results = run_spec(spec, out, address=args.address, num_cpus=args.num_cpus, executor=args.executor,
                               only=args.only, time_limit=time_limit, rebuild=args.rebuild_checkpoints)  # fmt: skip
        except ValueError as exc:
            parser.error(str(exc))
        except RunsFailedError as exc:  # the other runs went on; the failed ones resume once mended
            print(f"{len(exc.results)} runs finished ({len(spec.runs())} in the spec); results in {out}")
            parser.exit(1, f"{exc}\n" + "".join(f"  {name}: {why}\n" for name, why in exc.failures.items()))
        print(f"{len(results)} runs finished ({len(spec.runs())} in the spec); results in {out}")
    elif args.command == "export":
        try:
            path = export_agent(spec, out, args.variant, args.trajectory, args.to, args.exp_id, args.model, args.seed)
        except ValueError as exc:
            parser.error(str(exc))
        print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB); source: {path.parent / 'source.yml'}")
    elif args.command == "goal":
        try:
            print(
                goal_report(spec, out, Path(args.figures) if args.figures else out / "figures", parse_window(args.window)),
                end="",
            )
        except ValueError as exc:
            parser.error(str(exc))
    else:
        try:
            spec = spec if args.episodes is None else spec.upto(args.episodes)
        except ValueError as exc:
            parser.error(f"--{exc}")
        print(report(spec, out, Path(args.figures) if args.figures else None))


if __name__ == "__main__":
    main()
