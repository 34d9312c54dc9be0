"""The settings a run is made of: typed dataclasses, the rules on their values, the errors, the packaged data."""
