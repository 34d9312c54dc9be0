"""The run machinery: one experiment from settings to files, checkpoints, model files, logs, validation."""
