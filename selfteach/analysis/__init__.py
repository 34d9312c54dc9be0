"""Reading runs: the comparison of methods, sweeps' summaries, the scikit-activeml peers."""
