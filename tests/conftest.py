"""Settings for the whole suite: one thread per test process, the heavy tests first.

``make test`` runs two processes on two cores (pytest-xdist: ``-n 2 --dist loadfile``, a file at a time):
each takes one thread, and the files with ``slow`` tests (a subprocess, a sweep, a wheel) are handed out
first, so that short files fill the gaps at the end instead of one long test running alone.
"""

import pytest
import torch

torch.set_num_threads(1)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    heavy = {item.path for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.path not in heavy)  # stable: each file whole, in its order
