# Two commands for a new user: `make demo` (the main job) and `make test` (the suite).
# Both create or reuse a virtual environment in .venv and install everything into it.
# torch is pinned through constraints.txt (an unpinned torch pulls a multi-GB CUDA build here).

PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp
DEMO_ARGS ?=
# `make demo MODE=replay`: replay the agents in trained_agents/ (seconds) instead of training (minutes)
MODE ?= train
# where `python -m sb3_mpqdpg.experiments run` keeps the runs of experiments/*.yml (its default --out's parent),
# in git but for the models (experiments/results/.gitignore)
RESULTS ?= experiments/results

.PHONY: install test lint demo benchmark results clean

$(STAMP): setup.cfg pyproject.toml constraints.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e ".[dev,zoo,control,experiments]"
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(PY) -m pytest -q -n 2 tests

# ruff with SB3's rule set (pyproject.toml): the checks, then the formatting (`ruff format .` applies it)
lint: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

demo: $(STAMP)
	$(PY) -m sb3_mpqdpg.demo $(if $(filter replay,$(MODE)),--replay,) $(DEMO_ARGS)

benchmark: $(STAMP)
	$(PY) benchmarks/env_step.py
	$(PY) benchmarks/train_throughput.py

# Rebuild docs/results/{publish,publish_1500,publish_2000,publish_2500,learns_better}_report.md, their figures, the saturation of every
# run's policy snapshots (docs/results/snapshots.md) and the tracking study's report and goal table (docs/results/tracking_{report,goal}.md)
# from the runs under $(RESULTS), as they stand
# (a run folder copied in from another spec, whose config.json names that spec, is read there only;
# SPEC:NAME pairs: publish_1500.yml, publish_2000.yml and publish_2500.yml have publish.yml's name and runs, reported to
# 1500 / 2000 / 2500 episodes).
# A run's reading is kept in its snapshots/saturation.md; a snapshot newer than it (or all, where
# sb3_mpqdpg/diagnostics.py is newer) is read again, and the rows of snapshots no longer here are kept
# (a clone, or a run carried without its early snapshots: git keeps the readings, not the policies;
# rm $(RESULTS)/*/*/*/seed_*/snapshots/saturation.md redoes every reading whose snapshots are here).
results: $(STAMP)
	$(PY) -m sb3_mpqdpg.experiments results --out $(RESULTS)

clean:
	rm -rf $(VENV) runs demo_output *.egg-info
