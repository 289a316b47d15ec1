"""The chart's axis arithmetic, and every picture operation answering: an SVG or a 4xx, never
a 500, for any schema-valid input (the reliability issue's degenerate pictures)."""

from __future__ import annotations

import math

import pytest

from service.svg import _Scale, nice_ticks


@pytest.mark.parametrize(
    ("lo", "hi", "ticks"),
    [
        (0.0, 1.0, [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]),
        (-0.9, -0.05, [-1.0, -0.8, -0.6, -0.4, -0.2, 0.0]),
        (1e5, 4e6, [0.0, 1e6, 2e6, 3e6, 4e6]),
        (0.101, 0.158, [0.1, 0.12, 0.14, 0.16]),
    ],
)
def test_nice_ticks(lo: float, hi: float, ticks: list[float]) -> None:
    assert nice_ticks(lo, hi) == pytest.approx(ticks)


def test_ticks_cover_the_range() -> None:
    for lo, hi in [(-0.0123, 0.0456), (3.3, 3.31), (-7e-7, -2e-7), (12.0, 12.0)]:
        ticks = nice_ticks(lo, hi)
        assert ticks[0] <= lo and ticks[-1] >= hi
        assert ticks[0] < ticks[-1]
        assert 3 <= len(ticks) <= 12


@pytest.mark.parametrize(
    ("lo", "hi"),
    [
        (-0.3, -0.29999999999999),  # one point at double precision
        (0.0, 1e-14),  # a duration of 1e-14 s
        (1e-300, 1.00001e-300),
        (5e-324, 1e-323),  # subnormal
        (-1e308, 1e308),  # a width that overflows
        (1e300, 1e300),
        (0.0, 0.0),
        (float("nan"), 1.0),
    ],
)
def test_ticks_of_degenerate_ranges_are_two_or_more_distinct_finite_values(
    lo: float, hi: float
) -> None:
    ticks = nice_ticks(lo, hi)
    assert len(set(ticks)) >= 2 and all(math.isfinite(t) for t in ticks), ticks
    assert ticks == sorted(ticks)


def test_a_scale_of_no_width_maps_to_the_middle() -> None:
    assert _Scale(1.0, 1.0, 0.0, 100.0)(1.0) == 50.0
    assert _Scale(-1e308, 1e308, 0.0, 100.0)(0.0) == pytest.approx(50.0)
