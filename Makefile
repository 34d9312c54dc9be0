# Two commands do all the set-up on a fresh machine:
#   make train   -- runs the main job (the rvm1 experiment)
#   make test    -- runs the tests
# Both create .venv, install torch first, then the package with its test extras. `make test` also
# installs the cluster launchers (submitit, ray: about 360 MB) so that the tests compose and run
# every launcher.
# Which torch build: by default pip's own configuration decides (pip.conf, PIP_INDEX_URL): PyPI's
# Linux wheel of torch is the CUDA build (several GB); a machine configured for the CPU index gets
# the CPU build. To choose, name the wheel index:
#   make test TORCH_INDEX=https://download.pytorch.org/whl/cpu      # the CPU build (about 200 MB)
#   make test TORCH_INDEX=https://download.pytorch.org/whl/cu126    # a CUDA build
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
TORCH ?= torch==2.13.0
TORCH_INDEX ?=
TORCH_INDEX_ARG := $(if $(strip $(TORCH_INDEX)),--index-url $(TORCH_INDEX))
ARGS ?=
JOBS ?= 2

.PHONY: install test test-fast lint format train bench clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet $(TORCH_INDEX_ARG) $(TORCH)
	$(PY) -m pip install --quiet -e ".[dev]"
	touch $@

$(VENV)/.installed-cluster: $(VENV)/.installed
	$(PY) -m pip install --quiet -e ".[dev,cluster,bench,peers]"
	touch $@

install: $(VENV)/.installed

# pytest in JOBS processes (pytest-xdist), a test file to a process at a time (its module fixtures made once),
# the files with slow tests handed out first (tests/conftest.py).
XDIST = -n $(JOBS) --dist loadfile --no-loadscope-reorder
test: $(VENV)/.installed-cluster lint
	$(PY) -m pytest -q $(XDIST) $(ARGS)

# ruff (configured in pyproject.toml): the lint rules and the formatter's check; `make format` applies both.
# Then mypy (configured in pyproject.toml) type-checks selfteach/.
lint: $(VENV)/.installed
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

format: $(VENV)/.installed
	$(VENV)/bin/ruff check --fix .
	$(VENV)/bin/ruff format .

test-fast: install
	$(PY) -m pytest -q $(XDIST) -m "not slow" $(ARGS)

train: install
	$(VENV)/bin/selfteach-train +experiment=rvm1 $(ARGS)

# The benchmark table (docs/BENCHMARKS.md); `make bench ARGS="--headline 0 1 2 3 4"` runs `make train`'s job
# for those seeds and prints the band of its figures (h, labels, T, off-grid mm).
bench: install
	$(PY) -m pip install --quiet -e ".[bench,peers]"  # DEAP and the joblib launcher; scikit-learn's rows
	$(PY) scripts/bench.py $(ARGS)

clean:
	rm -rf $(VENV) outputs multirun
