# Stopping: a run ends at whichever rule is met first (G: METHOD.md §5.5).
defaults:
  - base_stopping

target_g: 0.9  # generalization G on the reachable grid
max_queries: 800  # examples sent to the teacher
max_labels: 1000000000  # examples the teacher labelled (queries less the unreachable)
max_steps: 300  # selection steps s
max_seconds: 285.0  # wall clock
max_movements: 1000000000  # lessons: movements of the arm, or (lessons: teacher) teacher queries
