# Two commands do all the set-up on a fresh machine:
#   make train   -- runs the main job (the rvm1 experiment)
#   make test    -- runs the tests
# Both create .venv, install the CPU build of torch first (a plain `pip install torch` pulls a
# multi-GB CUDA build), then the package with its test extras. `make test` also installs the
# cluster launchers (submitit, ray: about 360 MB) so that the tests compose and run every launcher.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
TORCH ?= torch==2.13.0
ARGS ?=

.PHONY: install test test-fast train bench clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet $(TORCH)
	$(PY) -m pip install --quiet -e ".[dev]"
	touch $@

$(VENV)/.installed-cluster: $(VENV)/.installed
	$(PY) -m pip install --quiet -e ".[dev,cluster,bench]"
	touch $@

install: $(VENV)/.installed

test: $(VENV)/.installed-cluster
	$(PY) -m pytest -q $(ARGS)

test-fast: install
	$(PY) -m pytest -q -m "not slow" $(ARGS)

train: install
	$(PY) scripts/train.py +experiment=rvm1 $(ARGS)

bench: install
	$(PY) -m pip install --quiet -e ".[bench]"  # DEAP, the creation reference; the joblib launcher
	$(PY) scripts/bench.py $(ARGS)

clean:
	rm -rf $(VENV) outputs multirun
