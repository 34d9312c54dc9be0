"""The loop's own parts beside ``selfteach.learner``: the budget and its stopping rules, the full-fit schedule,
a step's records and the run's summary, and the learner's state as a checkpoint holds it."""
