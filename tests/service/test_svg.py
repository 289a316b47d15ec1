"""The chart's axis arithmetic."""

from __future__ import annotations

import pytest

from service.svg import nice_ticks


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
