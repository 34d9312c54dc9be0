"""Settings for the whole suite: one thread per test process, the heavy tests first.

``make test`` runs two processes (pytest-xdist, ``-n 2``) on two cores: each takes one thread, and the
``slow`` tests (a subprocess, a sweep, a wheel) are handed out first, so that the short ones fill the
gaps at the end instead of one long test running alone.
"""

import pytest
import torch

torch.set_num_threads(1)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)  # stable: the file order otherwise
