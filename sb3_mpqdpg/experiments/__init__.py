"""Reproducing the paper's comparisons: specs, the runner, the report (Table I, Figs. 5-8), agent export.

One file a job: ``spec`` (what to run), ``folders`` (a run's folder and its readers), ``checkpoints``,
``training`` (one run), ``scheduling`` (a spec's runs on Ray or one after another), ``tables`` and ``figures``
(Table I and the paper's figures), ``report`` (both, for one spec), ``goal`` (the tracking goal), ``pages`` (the
generated results pages), ``export`` (published agents); ``python -m sb3_mpqdpg.experiments``.
"""

from sb3_mpqdpg.experiments.export import agent_folder, best_run, export_agent
from sb3_mpqdpg.experiments.report import report
from sb3_mpqdpg.experiments.tables import PAPER_TABLE_I, markdown_table, table_rows
from sb3_mpqdpg.experiments.training import RebuildMismatchError, run_one
from sb3_mpqdpg.experiments.folders import RunLockedError
from sb3_mpqdpg.experiments.scheduling import RunsFailedError, run_spec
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
