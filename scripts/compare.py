"""Compare self-teaching with its baselines: ``python scripts/compare.py [--quick] [key=value ...]``.

A thin wrapper around :func:`selfteach.analysis.compare.main`, the ``selfteach-compare`` command of an
installed package; ``--help`` lists the options.
"""

import sys

from selfteach.analysis.compare import main

if __name__ == "__main__":
    sys.exit(main())
