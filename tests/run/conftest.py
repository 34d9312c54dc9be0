"""What the run tests share: one uninterrupted tiny run, made once per test process."""

from pathlib import Path

import pytest
from helpers import tiny

from selfteach.run.experiment import run_experiment


@pytest.fixture(scope="session")
def reference(tmp_path_factory) -> Path:
    """An uninterrupted tiny run of 6 steps (resume, faults and the model file are checked against it)."""
    run = tmp_path_factory.mktemp("reference") / "run"
    run_experiment(tiny(6), run)
    return run
