"""Print a trained model's metrics on the task's grid and on fresh random targets the teacher answers.

Usage: python scripts/evaluate.py <run dir or model.pt> [--targets 1000] [--seed 1]
"""

import argparse
import json

from selfteach import load_model
from selfteach.tasks.metrics import evaluate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", help="run directory or model file")
    parser.add_argument("--targets", type=int, default=1000, help="fresh random targets (reachable, for an arm)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the fresh targets")
    args = parser.parse_args()
    model = load_model(args.model)
    task = model.build_task()
    fresh = task.random_answered(args.targets, args.seed)
    results = {
        "hidden": model.network.hidden_sizes,
        "grid": {"examples": len(task.space.examples), **evaluate(model.network, task.space.examples, task)},
        "fresh": {"examples": len(fresh), "seed": args.seed, **evaluate(model.network, fresh, task)},
    }
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
