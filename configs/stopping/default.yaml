# Stopping: a run ends at whichever rule is met first (G: METHOD.md §5.5).
defaults:
  - base_stopping

target_g: 0.95  # generalization G on the reachable grid
max_queries: 2000  # examples sent to the teacher
max_steps: 200  # selection steps s
max_seconds: 270.0  # wall clock
