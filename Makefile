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

# Rebuild the generated results pages from the runs under $(RESULTS), as they stand: every spec's report (and
# its report_episodes cuts), the tracking goal table, the saturation of every run's policy snapshots
# (sb3_mpqdpg/experiments/pages.py; docs/experiments.md, "Reports").
results: $(STAMP)
	$(PY) -m sb3_mpqdpg.experiments results --out $(RESULTS)

clean:
	rm -rf $(VENV) runs demo_output *.egg-info
