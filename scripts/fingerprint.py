"""Records of every experiment for a few steps, without wall-clock keys: the check that a refactor keeps
every method's run identical.

    python scripts/fingerprint.py --out before.json          # every configs/experiment/*.yaml
    python scripts/fingerprint.py --out after.json --compare before.json

Each experiment runs under a small budget (``--steps`` selection steps, capped adaptation); its records
and summary are written as JSON (floats as their repr, so equality is bit-equality). An experiment that
the settings refuse is recorded with its ConfigError's text, so a refusal that changes shows too.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import torch

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from selfteach.build import build_learner  # noqa: E402
from selfteach.cli import compose_settings  # noqa: E402
from selfteach.config.errors import ConfigError  # noqa: E402
from selfteach.learner import WALL_CLOCK_KEYS  # noqa: E402
from selfteach.run.validation import validate_settings as validate  # noqa: E402

SMALL = [
    "adaptation.max_iterations=60",
    "stopping.max_seconds=600",
    "logging.console=false",
    "logging.checkpoint=false",
    "logging.figures=false",
    "logging.tensorboard=false",
]


def clean(value):
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value)
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items() if k not in WALL_CLOCK_KEYS and not k.startswith("time")}
    if isinstance(value, list | tuple):
        return [clean(v) for v in value]
    return value


def fingerprint(name: str, steps: int) -> dict:
    overrides = [f"+experiment={name}", *SMALL, f"stopping.max_steps={steps}"]
    try:
        settings = compose_settings(overrides)
        validate(settings)
        learner = build_learner(settings)
        summary = learner.run()
    except ConfigError as err:
        return {"refused": str(err)}
    state = learner.state_dict()
    return {
        "records": clean(learner.history),
        "summary": clean(summary),
        "train": [float(state["train"]["inputs"].double().sum()), float(state["train"]["targets"].double().sum())],
    }


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--compare")
    p.add_argument("--steps", type=int, default=3)
    p.add_argument("--only", nargs="*")
    args = p.parse_args()
    torch.set_num_threads(1)
    names = args.only or sorted(f.stem for f in (ROOT / "configs" / "experiment").glob("*.yaml"))
    skip = {"pose6_5000"}  # the same method as pose6 under a larger budget
    results = {}
    for name in names:
        if name in skip:
            continue
        start = time.perf_counter()
        results[name] = fingerprint(name, args.steps)
        print(
            f"{name}: {time.perf_counter() - start:.1f} s", "refused" if "refused" in results[name] else "", flush=True
        )
    Path(args.out).write_text(json.dumps(results, indent=1, sort_keys=True))
    if args.compare:
        before = json.loads(Path(args.compare).read_text())
        differ = [n for n in results if n in before and before[n] != results[n]]
        for n in differ:
            print("DIFFERS:", n)
        print(f"{len(results) - len(differ)} of {len(results)} identical")
        return 1 if differ else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
