"""Comparing methods over seeds: the comparison's methods (configs/comparison/), launching it, the reference
loop that runs scikit-activeml's strategies and the Gaussian processes beside our learner, reading the runs
back into tables and figures, and sweeps' summaries."""
