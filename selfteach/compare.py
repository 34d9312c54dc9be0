"""``python -m selfteach.compare``, kept working: the code lives in :mod:`selfteach.analysis.compare`."""

from selfteach.analysis.compare import main

if __name__ == "__main__":
    raise SystemExit(main())
