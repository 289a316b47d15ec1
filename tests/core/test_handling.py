"""MIL-F-8785C (SPEC section 6): every cell of Tables VI-VIII and their boundaries, the compiled
rules themselves and the report that carries them."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import drcore
from drcore.physics import handling as hq
from drcore.standards import requirement_set

CLASSES = hq.CLASSES
MIL = requirement_set("MIL-F-8785C").table


def req(cls: int, cat: int, phase: int = 0) -> np.ndarray:
    """MIL-F-8785C's requirement row for codes (the set's data, turned into the table the
    compiled rules read)."""
    return MIL[hq.combination(cls, cat, phase)]


# Table VI, Level 1: (category, class, phase) -> (min zeta, min zeta omega_n, min omega_n),
# written out from SPEC section 6 cell by cell.
LEVEL1 = {
    **{("A", c, "CO"): (0.4, 0.0, 1.0) for c in ("IV",)},
    **{("A", c, "GA"): (0.4, 0.0, 1.0) for c in ("IV",)},
    **{("A", c, p): (0.19, 0.35, 1.0) for c in ("I", "IV") for p in ("",)},
    **{("A", "I", p): (0.19, 0.35, 1.0) for p in ("CO", "GA")},
    **{("A", c, p): (0.19, 0.35, 0.4) for c in ("II-C", "II-L", "III") for p in ("", "CO", "GA")},
    **{("B", c, ""): (0.08, 0.15, 0.4) for c in CLASSES},
    **{("C", c, ""): (0.08, 0.15, 1.0) for c in ("I", "II-C", "IV")},
    **{("C", c, ""): (0.08, 0.10, 0.4) for c in ("II-L", "III")},
}
LEVEL2 = (0.02, 0.05, 0.4)
LEVEL3 = (0.0, 0.0, 0.4)
ROLL = {  # Table VII: (category, class) -> maxima (s), Levels 1-3
    **{("A", c): (1.0, 1.4, 10.0) for c in ("I", "IV")},
    **{("A", c): (1.4, 3.0, 10.0) for c in ("II-C", "II-L", "III")},
    **{("B", c): (1.4, 3.0, 10.0) for c in CLASSES},
    **{("C", c): (1.0, 1.4, 10.0) for c in ("I", "II-C", "IV")},
    **{("C", c): (1.4, 3.0, 10.0) for c in ("II-L", "III")},
}
SPIRAL = {"A": (12.0, 8.0, 4.0), "B": (20.0, 8.0, 4.0), "C": (12.0, 8.0, 4.0)}


def _codes(cat: str, cls: str, phase: str) -> tuple[int, int, int]:
    return CLASSES.index(cls), hq.CATEGORIES.index(cat), hq.PHASES.index(phase)


def _required(row: tuple[float, float, float], wn: float, cls: str) -> float:
    z = max(row[0], row[1] / wn)
    return min(z, 0.7) if cls == "III" else z


@pytest.mark.parametrize(("cat", "cls", "phase"), sorted(LEVEL1))
@pytest.mark.parametrize("wn", [0.5, 1.2, 3.0])
def test_table_vi_every_cell(cat: str, cls: str, phase: str, wn: float) -> None:
    m = hq.dutch_roll_minima(req(*_codes(cat, cls, phase)), wn, 1.0)
    rows = (LEVEL1[(cat, cls, phase)], LEVEL2, LEVEL3)
    for k, row in enumerate(rows):
        assert m.zeta_omega_n[k] == pytest.approx(row[1])
        assert m.omega_n[k] == row[2]
        assert m.zeta[k] == pytest.approx(_required(row, wn, cls))
    # At each Level's boundary: met exactly at it, not just below (then the next Level).
    for k, row in enumerate(rows):
        if wn < row[2]:
            continue
        z = m.zeta[k]
        assert hq.dutch_roll_level(z, wn, m) == k + 1
        below = hq.dutch_roll_level(z - 1e-9, wn, m)
        expect = next((j + 1 for j in range(k + 1, 3) if z - 1e-9 >= m.zeta[j]), None)
        assert (None if math.isnan(below) else below) == expect


@pytest.mark.parametrize(("cat", "cls", "phase"), sorted(LEVEL1))
def test_table_vi_frequency_boundary(cat: str, cls: str, phase: str) -> None:
    row = LEVEL1[(cat, cls, phase)]
    w1 = row[2]
    m = hq.dutch_roll_minima(req(*_codes(cat, cls, phase)), w1, 1.0)
    assert hq.dutch_roll_level(0.9, w1, m) == 1
    m = hq.dutch_roll_minima(req(*_codes(cat, cls, phase)), w1 - 1e-9, 1.0)
    level = hq.dutch_roll_level(0.9, w1 - 1e-9, m)
    assert (None if math.isnan(level) else level) == (None if w1 == 0.4 else 2)
    m = hq.dutch_roll_minima(req(*_codes(cat, cls, phase)), 0.4 - 1e-9, 1.0)
    assert math.isnan(hq.dutch_roll_level(0.9, 0.4 - 1e-9, m))


def test_no_level_below_zero_damping() -> None:
    m = hq.dutch_roll_minima(req(0, 1, 0), 2.0, 1.0)
    assert hq.dutch_roll_level(0.0, 2.0, m) == 3
    assert math.isnan(hq.dutch_roll_level(-1e-9, 2.0, m))
    assert math.isnan(hq.dutch_roll_level(math.nan, 2.0, m))


@pytest.mark.parametrize("phi_beta", [0.0, 5.0, 10.0, 40.0])
def test_increment_above_twenty(phi_beta: float) -> None:
    wn = 2.0
    m = hq.dutch_roll_minima(req(0, 1, 0), wn, phi_beta)  # Class I, Category B
    x = wn * wn * phi_beta
    rise = max(0.0, x - 20.0)
    for k, base, inc in zip(range(3), (0.15, 0.05, 0.0), (0.014, 0.009, 0.005), strict=True):
        assert m.zeta_omega_n[k] == pytest.approx(base + inc * rise)


def test_class_iii_zeta_cap() -> None:
    # omega_n 0.4 and a large increment: the required zeta would pass 0.7.
    m = hq.dutch_roll_minima(req(3, 0, 0), 0.4, 1000.0)
    assert max(m.zeta) == 0.7
    m_other = hq.dutch_roll_minima(req(0, 1, 0), 0.4, 1000.0)
    assert m_other.zeta[0] > 0.7


@pytest.mark.parametrize(("cat", "cls"), sorted(ROLL))
def test_table_vii_every_cell(cat: str, cls: str) -> None:
    limits = hq.roll_maxima(req(CLASSES.index(cls), hq.CATEGORIES.index(cat)))
    assert limits == ROLL[(cat, cls)]
    for k, t in enumerate(limits):
        assert hq.level_at_most(t, limits) == k + 1
        over = hq.level_at_most(t + 1e-9, limits)
        assert (None if math.isnan(over) else over) == (k + 2 if k < 2 else None)


@pytest.mark.parametrize("cls", CLASSES)
@pytest.mark.parametrize("cat", ["A", "B", "C"])
def test_table_viii_every_cell(cat: str, cls: str) -> None:
    limits = hq.spiral_minima(req(CLASSES.index(cls), hq.CATEGORIES.index(cat)))
    assert limits == SPIRAL[cat]
    for k, t2 in enumerate(limits):
        level, t = hq.spiral_level(math.log(2.0) / t2, limits)
        assert level == k + 1 and t == pytest.approx(t2)
        level, _ = hq.spiral_level(math.log(2.0) / (t2 - 1e-6), limits)
        assert (None if math.isnan(level) else level) == (k + 2 if k < 2 else None)
    assert hq.spiral_level(-0.1, limits)[0] == 1  # convergent
    assert math.isnan(hq.spiral_level(-0.1, limits)[1])


def test_roll_spiral_minima() -> None:
    for combo in range(hq.COMBINATIONS):
        if not np.isnan(MIL[combo, 0]):
            assert hq.roll_spiral_minima(MIL[combo]) == (0.5, 0.3, 0.15)
    limits = hq.roll_spiral_minima(req(0, 0))
    assert [hq.level_at_least(x, limits) for x in limits] == [1, 2, 3]
    assert math.isnan(hq.level_at_least(0.15 - 1e-9, limits))


# The report


def _jet(**changes: Any) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    return {**jet, "derivatives": {**jet["derivatives"], **changes}}


def test_report_shape_and_consistency() -> None:
    rep = drcore.evaluate(_jet(), handling_qualities={"class": "III", "category": "B"})
    h = rep["handling_qualities"]
    assert h is not None
    assert (h["standard"], h["class"], h["category"], h["flight_phase"]) == (
        "MIL-F-8785C", "III", "B", None,
    )  # fmt: skip
    for m, res in rep["methods"].items():
        dr = h["dutch_roll"][m]
        zeta, wn = res["damping_ratio"], res["natural_frequency_rad_s"]
        reqs = {r["quantity"]: r for r in dr["requirements"]}
        assert reqs["damping_ratio"]["value"] == zeta
        assert reqs["natural_frequency_rad_s"]["value"] == wn
        assert dr["phi_beta"] == res["phi_beta_ratio"]
        m3 = hq.dutch_roll_minima(req(3, 1, 0), wn, dr["phi_beta"])
        level = hq.dutch_roll_level(zeta, wn, m3)
        assert dr["level"] == (None if math.isnan(level) else int(level))
    assert h["roll"] is not None and h["roll"]["maximum_s"] == [1.4, 3.0, 10.0]
    assert h["roll"]["time_constant_s"] == rep["other_modes"]["roll"]["time_constant_s"]
    assert h["spiral"] is not None and h["spiral"]["minimum_s"] == [20.0, 8.0, 4.0]
    assert h["roll_spiral"] is None


def test_absent_unless_asked() -> None:
    assert drcore.evaluate(_jet())["handling_qualities"] is None


def test_exact_solved_for_it_when_not_asked() -> None:
    rep = drcore.evaluate(
        _jet(), ["traditional"], handling_qualities={"class": "I", "category": "A"}
    )
    h = rep["handling_qualities"]
    assert h is not None and h["roll"] is not None and h["roll"]["level"] == 1
    assert list(h["dutch_roll"]) == ["traditional"]


def test_coupled_roll_spiral() -> None:
    from tests.core.test_exact import UNSTABLE  # roll and spiral merged into a pair

    rep = drcore.evaluate(UNSTABLE, handling_qualities={"class": "I", "category": "C"})
    h = rep["handling_qualities"]
    assert h is not None
    assert rep["other_modes"]["roll_spiral"] is not None
    assert h["roll"] is None and h["spiral"] is None
    rs = h["roll_spiral"]
    assert rs is not None
    assert rs["zeta_omega_n_rad_s"] == pytest.approx(
        rep["other_modes"]["roll_spiral"]["damping_rate_per_s"]
    )


def test_batches_mix_and_match_single() -> None:
    a = {**_jet(), "handling_qualities": {"class": "IV", "category": "A", "flight_phase": "CO"}}
    b = _jet()
    reps = drcore.evaluate_batch([a, b])
    assert reps[0]["handling_qualities"]["flight_phase"] == "CO"
    assert reps[1]["handling_qualities"] is None
    assert reps[0] == drcore.evaluate(a)


def test_columns_and_sweep_levels() -> None:
    jet = drcore.examples()["jet-transport"]
    cols: dict[str, Any] = {
        k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")
    }
    cols.update(jet["derivatives"])
    values = np.linspace(0.0, 0.2, 5)
    cols["Cn_beta"] = values
    spec = {"class": "I", "category": "A"}
    res = drcore.evaluate_columns(cols, "imperial", ["exact", "improved"], handling_qualities=spec)
    s = drcore.sweep(jet, "Cn_beta", values, ["exact", "improved"], handling_qualities=spec)
    for i, v in enumerate(values):
        one = drcore.evaluate(
            _jet(Cn_beta=float(v)), ["exact", "improved"], handling_qualities=spec
        )
        h = one["handling_qualities"]
        assert h is not None
        for m in ("exact", "improved"):
            col = res[m]["hq_level"]
            got = None if np.ma.is_masked(col[i]) else int(col[i])
            assert got == h["dutch_roll"][m]["level"] == s["methods"][m]["handling_level"][i]
        roll = res["handling_qualities"]["roll_level"]
        assert (None if np.ma.is_masked(roll[i]) else int(roll[i])) == (h["roll"] or {}).get(
            "level"
        )


@pytest.mark.parametrize(
    ("spec", "param"),
    [
        ({"class": "V", "category": "A"}, "handling_qualities.class"),
        ({"class": "I", "category": "D"}, "handling_qualities.category"),
        ({"class": "I", "category": "B", "flight_phase": "CO"}, "handling_qualities.flight_phase"),
        ({"class": "I", "category": "A", "flight_phase": "XX"}, "handling_qualities.flight_phase"),
        ({"class": "I", "category": "A", "level": 1}, "handling_qualities.level"),
        ("I", "handling_qualities"),
    ],
)
def test_bad_requests_name_the_field(spec: Any, param: str) -> None:
    with pytest.raises(drcore.InputError) as info:
        drcore.evaluate({**_jet(), "handling_qualities": spec})
    assert info.value.param == param
