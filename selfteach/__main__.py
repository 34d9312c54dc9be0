"""``python -m selfteach [key=value ...]``: the same as ``selfteach-train`` (what comparisons launch)."""

from selfteach.cli import train

if __name__ == "__main__":
    train()
