"""``python -m selfteach.peers``, kept working: the code lives in :mod:`selfteach.analysis.peers`."""

from selfteach.analysis.peers import main

if __name__ == "__main__":
    raise SystemExit(main())
