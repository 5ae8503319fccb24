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

.PHONY: install test demo benchmark clean

$(STAMP): setup.cfg pyproject.toml constraints.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e ".[dev,zoo,control,experiments]"
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(PY) -m pytest -q -n 2 tests

demo: $(STAMP)
	$(PY) -m sb3_mpqdpg.demo $(if $(filter replay,$(MODE)),--replay,) $(DEMO_ARGS)

benchmark: $(STAMP)
	$(PY) benchmarks/env_step.py
	$(PY) benchmarks/train_throughput.py

clean:
	rm -rf $(VENV) runs demo_output *.egg-info
