"""The report of a spec: Table I beside the paper's, the flattening, seeds, progress and runs tables
(:mod:`sb3_mpqdpg.experiments.tables`), and the figures (:mod:`sb3_mpqdpg.experiments.figures`).
"""

from __future__ import annotations

from pathlib import Path

from sb3_mpqdpg.experiments.figures import figures
from sb3_mpqdpg.experiments.spec import Spec, repo_relative
from sb3_mpqdpg.experiments.tables import flattening_table, markdown_table, progress_table, runs_table, seeds_table


def report(spec: Spec, out: Path, figures_folder: Path | None = None) -> str:
    extra = "".join(f", {row} also {seeds}" for row, seeds in spec.extra_seeds.items())
    text = f"# {spec.name}: {spec.episodes} episodes, seeds {spec.seeds}{extra}\n\n" + markdown_table(spec, out)
    text += "\n" + flattening_table(spec, out)
    text += "\n" + progress_table(spec, out)
    text += "\n" + seeds_table(spec, out)
    text += "\n" + runs_table(spec, out)
    paths = figures(spec, out, figures_folder or (out / "figures"))
    text += "\nFigures:\n\n" + "\n".join(f"- {repo_relative(p)}" for p in paths) + "\n"
    out.mkdir(parents=True, exist_ok=True)  # a spec none of whose runs has started
    (out / "report.md").write_text(text)
    return text
