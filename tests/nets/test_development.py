"""Development (eq. 9): when the error has stalled, by hand and in its relative form."""

import pytest

from selfteach.config.settings import DevelopmentSettings
from selfteach.nets.development import Development


def test_development_follows_eq9_by_hand():
    dev = Development(DevelopmentSettings(nu=5, interval=10, tolerance=0.01))
    n, o = 2, 5  # N·O = 10
    assert dev.observe(10.0, n, o) is False  # first test only records E
    assert dev.observe(6.0, n, o) is False  # ΔE = 4, ΔE_sum = 4, ΔE_avg = 0.4
    assert dev.delta_sum == pytest.approx(4.0) and dev.delta_avg == pytest.approx(0.4)
    assert dev.observe(5.0, n, o) is False  # ΔE = 1, ΔE_sum = 1 + 2 = 3, avg 0.3
    assert dev.delta_sum == pytest.approx(3.0)
    # ΔE = 0 from here: ΔE_sum halves, 1.5, 0.75, 0.375, 0.1875 (ΔE_avg 0.15 ... 0.01875, all >= 0.01) ...
    assert [dev.observe(5.0, n, o) for _ in range(4)] == [False, False, False, False]
    assert dev.delta_avg == pytest.approx(0.01875)
    assert dev.observe(5.0, n, o) is True  # ... 0.09375 -> ΔE_avg 0.009375 < 0.01: stalled, grow
    assert dev.delta_avg == pytest.approx(0.009375)
    assert dev.due(20) and not dev.due(15) and not dev.due(0)
    # the relative criterion compares ΔE_avg with tolerance x E_avg = 0.01 x 5 / 10 = 0.005 instead: not yet
    rel = Development(DevelopmentSettings(nu=5, interval=10, tolerance=0.01, criterion="relative"))
    assert [rel.observe(e, n, o) for e in (10.0, 6.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0)] == [False] * 7 + [False]
    assert rel.observe(5.0, n, o) is True  # ΔE_avg 0.0046875 < 0.005


def test_relative_eq9_fires_on_a_slowly_falling_error_where_the_absolute_test_does_not():
    absolute = Development(DevelopmentSettings(interval=10, tolerance=1e-4))
    relative = Development(DevelopmentSettings(interval=10, tolerance=1e-2, criterion="relative"))
    fired_abs = fired_rel = False
    error = 100.0
    for _ in range(20):
        error *= 0.999  # falls by 0.1 % per Δt: ΔE_avg = 0.1 per unit, far above 1e-4
        fired_abs |= absolute.observe(error, 1, 1)
        fired_rel |= relative.observe(error, 1, 1)
    assert not fired_abs and fired_rel
