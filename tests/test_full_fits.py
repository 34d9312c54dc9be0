"""Full fits where results are read (adaptation.full_fit_every): the step whose labels reach each multiple runs its
phase to max_iterations and may grow, the capped steps between them neither grow nor are evaluated, the records
say which steps were full fits, and a run resumed at a full fit is the run through, bit for bit."""

from __future__ import annotations

import math

from helpers import LBFGS, records, same_weights, tiny, weights, without_wall

from selfteach.build import build_learner
from selfteach.config.settings import ExperimentSettings
from selfteach.run.experiment import run_experiment

CAP, FULL = 5, 3000
ROUND = 50  # the read fit's rounds (adaptation.final_rounds): two convergence checks a round (check_every 25)


def scheduled(steps: int) -> ExperimentSettings:
    """Random picks from the reachable grid, λ = 5 from one seed example (labels 1, 6, 11, ...): full fits every 10
    labels at steps 3, 5, 7 (11, 21, 31 labels) and at the step the run stops on."""
    s = tiny(steps, **LBFGS)
    s.creation.source, s.selection.strategy = "pool", "random"
    s.adaptation.max_iterations, s.adaptation.step_iterations, s.adaptation.full_fit_every = FULL, CAP, 10
    s.logging.console = False
    return s


def test_full_fits_at_each_multiple_of_labels_grow_and_the_steps_between_are_capped_and_not_read():
    learner = build_learner(scheduled(8))
    calls, real = [], learner.adaptation.train

    def train(*args, budget=None, steps=1, **kwargs):
        result = real(*args, budget=budget, steps=steps, **kwargs)
        calls.append((learner.step, budget, args[4] is not None, steps, result))
        return result

    learner.adaptation.train = train
    summary = learner.run()
    assert summary["stop_reason"] == "max_steps"
    # (step, budget, asked to grow); step 8 stops the run: capped first, then fitted fully as the read net
    assert [c[:3] for c in calls] == [
        (1, CAP, False),
        (2, CAP, False),
        (3, FULL, True),
        (4, CAP, False),
        (5, FULL, True),
        (6, CAP, False),
        (7, FULL, True),
        (8, CAP, False),
        (8, FULL, True),
    ]
    # a full fit may take one development stage (max_stages_per_step) for each step since the last full fit
    assert [c[3] for c in calls if c[2]] == [3, 2, 2, 1]
    for step, _budget, grows, _, result in calls:
        if grows:  # ran to the convergence rule or spent max_iterations (the last step's on top of its capped start)
            spent = result.stop_reason == "iterations" and result.iterations >= FULL
            assert result.converged or result.reached or spent, (step, result.stop_reason)
        else:
            assert result.iterations <= CAP and not result.grown
    grew = {c[0] for c in calls if c[4].grown}
    assert grew and grew <= {3, 5, 7, 8}  # it grew, at full fits only
    assert len(calls[2][4].grown) >= 2  # the first full fit stands for 3 steps: more than max_stages_per_step 1
    flags = [r["train/full_fit"] for r in learner.history]
    assert flags == [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 1.0]
    assert [r["search/labelled"] for r in learner.history if r["train/full_fit"]] == [11, 21, 31, 36]
    for r in learner.history:  # only full fits are measured: every metric reads a converged net
        evaluated = not math.isnan(r["grid/G"]) and not math.isnan(r["offgrid/position_error_mm"])
        assert evaluated == bool(r["train/full_fit"]), r["step"]
        assert r["net/grown"] == 0 or r["train/full_fit"]
    assert summary["evaluated_step"] == 8 and summary["hidden"] == learner.history[-1]["net/hidden"] > 1


def test_without_full_fits_the_records_carry_no_flag_and_every_step_is_measured():
    s = scheduled(4)
    s.adaptation.full_fit_every = None
    learner = build_learner(s)
    learner.run()
    assert all("train/full_fit" not in r and not math.isnan(r["grid/G"]) for r in learner.history)


def test_a_run_with_full_fits_resumed_at_a_full_fit_is_bit_identical_to_one_run_through(tmp_path):
    """The schedule reads the last full fit from the records, which the checkpoint holds: a run stopped at a full fit
    (step 5) and resumed to step 8 makes the same decisions as the run through."""
    through = run_experiment(scheduled(8), tmp_path / "through")
    run = tmp_path / "halves"
    first = run_experiment(scheduled(5), run)
    assert first["stop_reason"] == "max_steps"
    again = ExperimentSettings(resume=str(run))
    again.stopping.max_steps = 8
    summary = run_experiment(again, run)
    assert records(run) == records(tmp_path / "through")
    assert [r["train/full_fit"] for r in records(run)] == [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 1.0]
    assert same_weights(weights(run), weights(tmp_path / "through"))
    assert without_wall(summary) == without_wall(through)


def rounds_run(final_rounds: int) -> tuple[dict, list]:
    """Capped phases of CAP iterations and a read fit of ROUND iterations a round (short of convergence on this run), with
    adaptation.final_rounds rounds at most; (summary, the last step's calls: budget, result)."""
    s = tiny(4, **LBFGS)
    s.creation.source, s.selection.strategy = "pool", "random"
    s.adaptation.max_iterations, s.adaptation.step_iterations, s.adaptation.final_rounds = ROUND, CAP, final_rounds
    s.logging.console = False
    learner = build_learner(s)
    calls, real = [], learner.adaptation.train

    def train(*args, budget=None, **kwargs):
        result = real(*args, budget=budget, **kwargs)
        calls.append((learner.step, budget, result))
        return result

    learner.adaptation.train = train
    summary = learner.run()
    return summary, learner.history, [c[1:] for c in calls if c[0] == learner.step]


def test_the_fit_a_run_stops_on_goes_on_in_rounds_until_it_converges():
    one, one_history, one_last = rounds_run(1)
    many, many_history, many_last = rounds_run(100)
    assert one["stop_reason"] == many["stop_reason"] == "max_steps"
    # one round: the capped phase, then max_iterations that end short of convergence (what the rounds are for)
    assert [budget for budget, _ in one_last] == [CAP, ROUND]
    assert one_last[-1][1].stop_reason == "iterations"
    # rounds: max_iterations again while a round ends on its budget, until one converges, well before the limit
    budgets, results = [b for b, _ in many_last], [r for _, r in many_last]
    assert budgets[0] == CAP and set(budgets[1:]) == {ROUND} and 3 <= len(budgets) < 101
    assert all(r.stop_reason == "iterations" for r in results[1:-1])
    assert results[-1].converged or results[-1].reached
    assert many_history[-1]["train/converged"] or many_history[-1]["train/reached_precision"]
    # only the read fit differs: the steps before it are the same run; the read net fits D better
    assert [without_wall(r) for r in one_history[:-1]] == [without_wall(r) for r in many_history[:-1]]
    assert many_history[-1]["train/error"] < one_history[-1]["train/error"]
