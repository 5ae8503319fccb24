"""Reproducing the paper's comparisons: specs, the Ray runner, the report (Table I, Figs. 5-8), agent export."""

from sb3_mpqdpg.experiments.export import agent_folder, best_run, export_agent

from sb3_mpqdpg.experiments.report import PAPER_TABLE_I, markdown_table, report, table_rows
from sb3_mpqdpg.experiments.runner import RebuildMismatchError, RunLockedError, RunsFailedError, run_one, run_spec
from sb3_mpqdpg.experiments.spec import RunConfig, Spec, load_spec

__all__ = [
    "PAPER_TABLE_I",
    "RebuildMismatchError",
    "RunConfig",
    "RunLockedError",
    "RunsFailedError",
    "Spec",
    "agent_folder",
    "best_run",
    "export_agent",
    "load_spec",
    "markdown_table",
    "report",
    "run_one",
    "run_spec",
    "table_rows",
]
