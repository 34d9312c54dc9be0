"""What is learned: the task interface, the grid tasks and their teachers, the input codes, the metrics."""
