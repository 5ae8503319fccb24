"""The generated results pages (``make results``): every spec's report, the tracking goal, the actors' saturation.

For each spec in ``experiments/*.yml`` with at least one run's folder under ``RESULTS/<spec name>``: its report to
``docs/results/<spec file>_report.md`` with its figures in ``docs/figures/<spec file>/``, and for each of its
``report_episodes`` E the same read to E episodes a row (``<spec file>_<E>_report.md``, ``<spec file>_<E>/``);
for a spec evaluated on the classical controllers' 20 starts (``eval_seed: 0``, ``eval_episodes: 20``), the goal
table to ``docs/results/<spec file>_goal.md``; and
``docs/results/snapshots.md``: every run with policy snapshots, the saturation of its actors over training
(each run's ``snapshots/saturation.md``, brought up to date where the snapshots are here).
"""

from __future__ import annotations

from pathlib import Path

from sb3_mpqdpg.experiments.goal import goal_report
from sb3_mpqdpg.experiments.report import report
from sb3_mpqdpg.experiments.spec import REPO_ROOT, load_spec

SNAPSHOTS_PAGE = "snapshots.md"


def write_results_pages(
    specs: Path = REPO_ROOT / "experiments", results: Path | None = None, docs: Path = REPO_ROOT / "docs"
) -> list[Path]:
    """Write the pages (see the module docstring) and return them; ``results`` defaults to ``specs/results``."""
    results = Path(results) if results is not None else Path(specs) / "results"
    written = []
    with_data = []
    for spec_file in sorted(Path(specs).glob("*.yml")):
        spec = load_spec(spec_file)
        out = results / spec.name
        if not any(cfg.folder(out).is_dir() for cfg in spec.runs()):  # no run of it here: nothing to report
            continue
        with_data.append(spec.name)
        page = docs / "results" / f"{spec_file.stem}_report.md"
        page.write_text(report(spec, out, docs / "figures" / spec_file.stem))
        written.append(page)
        for episodes in spec.report_episodes:  # the spec read to a shorter budget (report --episodes)
            page = docs / "results" / f"{spec_file.stem}_{episodes}_report.md"
            page.write_text(report(spec.upto(episodes), out, docs / "figures" / f"{spec_file.stem}_{episodes}"))
            written.append(page)
        if spec.eval_seed == 0 and spec.eval_episodes == 20:
            page = docs / "results" / f"{spec_file.stem}_goal.md"
            page.write_text(goal_report(spec, out, docs / "figures" / spec_file.stem))
            written.append(page)
    page = docs / "results" / SNAPSHOTS_PAGE
    page.write_text(snapshots_page(results, sorted(set(with_data))))
    return [*written, page]


def snapshots_page(results: Path, spec_names: list[str]) -> str:
    """The saturation readings of every run with policy snapshots in the specs' folders, in order."""
    from sb3_mpqdpg.diagnostics import READING_FILE, over_training
    from sb3_mpqdpg.experiments.folders import recorded_config

    lines = ["# Actor saturation over training, every run with policy snapshots (`make results`)", ""]
    for name in spec_names:
        for run in sorted((results / name).glob("*/*/seed_*")):
            if not (run / "snapshots").is_dir() or recorded_config(run).spec_name != name:
                continue
            cache = run / "snapshots" / READING_FILE
            if any((run / "snapshots").glob("*.zip")):
                text = over_training(run, update_cache=True)  # reads only the snapshots the reading lacks
            elif cache.exists():
                text = cache.read_text().rstrip("\n")
            else:
                continue
            lines += [f"## {run.relative_to(results).as_posix()}", "", text, ""]
    return "\n".join(lines)
