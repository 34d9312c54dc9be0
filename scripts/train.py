"""Train a self-teaching network: ``python scripts/train.py +experiment=rvm1 [key=value ...]``.

A thin wrapper around :func:`selfteach.cli.train`, the ``selfteach-train`` command of an
installed package (which works from any directory); see there for what a run writes.
"""

from selfteach.cli import train

if __name__ == "__main__":
    train()
