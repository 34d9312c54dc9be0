"""The README's headline (make train, seed 0) lies in the band that seeds 0-4 span, on any CPU.

One seed's exact path depends on the CPU's floating point: BLAS rounds differently on another
processor and the growth decisions amplify the last digits (with every phase to 2,000 iterations seed
0 gave h = 31, |D| = 486, T = 1.86e10, 8.8 mm on an Intel Xeon and h = 36, 446, 1.95e10, 9.1 mm on an
AMD EPYC). So the test holds the run to the band, not to one machine's digits. Seeds 0-4 on the Intel
Xeon with make train's schedule (``python scripts/bench.py --headline 0 1 2 3 4``): h 16-21, |D|
376-631, T 0.25-0.91e10, off-grid 7.4-16.2 mm, every run stopped at G >= 0.9. Each bound below lies
about half the measured range beyond it (h on the staircase of nu = 5 units), so another CPU's seeds
fit as well.
"""

from __future__ import annotations

import pytest

from selfteach.analysis import bench

# figure: (low, high), both inclusive
BAND = {
    "hidden": (11, 26),
    "train_size": (250, 760),
    "weight_updates": (1e9, 1.5e10),
    "offgrid_mm": (3.0, 20.0),
    "grid_G": (0.9, 1.0),  # the rvm1 budget's target_g
}


def outside(row: dict, band: dict = BAND) -> list[str]:
    """Each figure of ``row`` outside its band, with its value and the band."""
    return [f"{k} = {row[k]:g} outside [{lo:g}, {hi:g}]" for k, (lo, hi) in band.items() if not lo <= row[k] <= hi]


def test_outside_names_every_figure_off_its_band():
    row = {"hidden": 16, "train_size": 376, "weight_updates": 2.5e9, "offgrid_mm": 10.9, "grid_G": 0.91}
    assert outside(row) == []
    assert outside({**row, "hidden": 61, "offgrid_mm": 25.0}) == [
        "hidden = 61 outside [11, 26]",
        "offgrid_mm = 25 outside [3, 20]",
    ]


@pytest.mark.slow
def test_make_train_lands_in_the_band_of_seeds_0_to_4(tmp_path):
    (row,) = bench.headline([0], tmp_path)  # selfteach-train +experiment=rvm1 seed=0, about 10 s
    assert row["stop_reason"] == "target_g", row
    assert outside(row) == [], row
    assert row["labelled"] >= row["train_size"]  # every example trained on was labelled
