"""The queries each method needs to reach a fixed error (twice the box pool's final one), on fabricated histories."""

from __future__ import annotations

import math

import pytest

from selfteach.analysis import runs, tables

KEY = "offgrid/position_error_mm"


def _comparison(tmp_path, histories: dict[str, list[list[tuple[int, float]]]]) -> runs.Comparison:
    """A comparison whose method m's seed s has the records (queries, error) of ``histories[m][s]``."""
    return runs.Comparison(
        tmp_path,
        {
            m: [
                runs.MethodRun(m, s, tmp_path, {}, [{"search/queries": q, KEY: e} for q, e in records])
                for s, records in enumerate(seeds)
            ]
            for m, seeds in histories.items()
        },
    )


def test_the_level_is_twice_the_references_final_error_and_the_ratio_its_queries(tmp_path):
    comparison = _comparison(
        tmp_path,
        {
            # final errors 20 and 30: the level is 2 x 25 = 50 mm; reached at 200 and 100 queries (mean 150)
            "box": [[(1, 300.0), (100, 60.0), (200, 45.0), (400, 20.0)], [(1, 300.0), (100, 49.0), (400, 30.0)]],
            # at 50 and 100 queries (mean 75): half the box's
            "self": [[(1, 300.0), (50, 50.0), (400, 10.0)], [(1, 200.0), (50, 51.0), (100, 12.0)]],
            # one seed of two gets there, at 300: twice the box's
            "late": [[(1, 300.0), (300, 40.0)], [(1, 300.0), (400, 80.0)]],
            "never": [[(1, 300.0), (400, 60.0)]],
        },
    )
    reach = tables.reach_rows(comparison, "box")
    assert reach.level == pytest.approx(50.0) and reach.reference == "box"
    assert reach.queries == {
        "box": [200.0, 100.0],
        "self": [50.0, 100.0],
        "late": [300.0, None],
        "never": [None],
    }
    assert reach.ratio("box") == pytest.approx(1.0)
    assert reach.ratio("self") == pytest.approx(0.5)
    assert reach.ratio("late") == pytest.approx(2.0)
    assert math.isnan(reach.ratio("never"))
    lines = tables.reach_table(reach).splitlines()
    assert lines[0] == "| method | queries to ≤ 50.0 mm | ÷ `box` |"
    assert lines[3] == "| `self` | 75 ± 35 | 0.500 |"
    assert lines[4] == "| `late` | 300 (1/2) | 2.000 |"
    assert lines[5] == "| `never` | not reached | – |"
    # another factor moves the level: 1.2 x 25 = 30 mm, which the box reaches only at its runs' ends
    assert tables.reach_rows(comparison, "box", factor=1.2).queries["box"] == [400.0, 400.0]
    with pytest.raises(ValueError, match="no runs of the reference 'gp'"):
        tables.reach_rows(comparison, "gp")


def test_the_effect_of_dimension_is_the_ratio_at_three_inputs_against_six(tmp_path):
    # three inputs: self-teaching needs as many queries as the box pool; six: a quarter of them
    three = _comparison(tmp_path, {"box": [[(1, 100.0), (80, 40.0), (200, 20.0)]], "self": [[(1, 90.0), (80, 39.0)]]})
    six = _comparison(tmp_path, {"box": [[(1, 100.0), (400, 80.0), (800, 40.0)]], "self": [[(1, 90.0), (100, 70.0)]]})
    assert tables.reach_rows(three, "box").ratio("self") == pytest.approx(1.0)
    assert tables.reach_rows(six, "box").ratio("self") == pytest.approx(0.25)
