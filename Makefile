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
	for spec in publish:publish publish_1500:publish publish_2000:publish publish_2500:publish learns_better:learns_better; do \
	  name=$${spec#*:}; spec=$${spec%%:*}; \
	  $(PY) -m sb3_mpqdpg.experiments report experiments/$$spec.yml --out $(RESULTS)/$$name \
	    --figures docs/figures/$$spec > docs/results/$${spec}_report.md || exit 1; \
	done
	{ echo "# Actor saturation over training, every run with policy snapshots (\`make results\`)"; echo; \
	  for run in $(RESULTS)/*/*/*/seed_*; do \
	    test -d $$run/snapshots || continue; \
	    spec=$${run#$(RESULTS)/}; spec=$${spec%%/*}; \
	    grep -q "\"spec_name\": \"$$spec\"" $$run/config.json || continue; \
	    echo "## $${run#$(RESULTS)/}"; echo; \
	    cache=$$run/snapshots/saturation.md; \
	    if [ -n "$$(find $$run/snapshots -name '*.zip')" ] && { [ ! -f $$cache ] || \
	       [ sb3_mpqdpg/diagnostics.py -nt $$cache ] || [ -n "$$(find $$run/snapshots -name '*.zip' -newer $$cache)" ]; }; then \
	      $(PY) -m sb3_mpqdpg.diagnostics --snapshots $$run --update-cache > /dev/null || exit 1; \
	    fi; \
	    cat $$cache; echo; \
	  done; } > docs/results/snapshots.md
	$(PY) -m sb3_mpqdpg.experiments report experiments/tracking.yml --out $(RESULTS)/tracking \
	  --figures docs/figures/tracking > docs/results/tracking_report.md
	$(PY) -m sb3_mpqdpg.experiments goal experiments/tracking.yml --out $(RESULTS)/tracking \
	  --figures docs/figures/tracking > docs/results/tracking_goal.md

clean:
	rm -rf $(VENV) runs demo_output *.egg-info
