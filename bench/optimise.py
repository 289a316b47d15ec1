"""What should I change? The smallest change of yaw damping C_n,rbar that gives the jet a
Level 1 Dutch roll (MIL-F-8785C, Class III, Category B), found by Newton's method on the exact
damping ratio with drcore's gradients: each step is one call that returns the value, the Level's
required zeta and d zeta / d C_n,rbar together.

    python bench/optimise.py
"""

from __future__ import annotations

from typing import Any

import drcore

CALLS = 0


def _step(ac: dict[str, Any]) -> tuple[float, float, int | None]:
    """zeta, d zeta / d Cn_rbar and the Level: one evaluation."""
    global CALLS
    CALLS += 1
    cols: dict[str, Any] = {
        k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")
    }
    cols.update(ac["derivatives"])
    res = drcore.evaluate_columns(
        cols, "imperial", ["exact"], jacobian=["Cn_rbar"],
        handling_qualities={"class": "III", "category": "B"},
    )["exact"]  # fmt: skip
    zeta = float(res["damping_ratio"][0])
    dzeta = float(res["d_damping_ratio_d_Cn_rbar"][0])
    level = None if res["hq_level"].mask[0] else int(res["hq_level"][0])
    return zeta, dzeta, level


def main() -> None:
    jet = drcore.examples()["jet-transport"]
    spec = {"class": "III", "category": "B"}
    rep = drcore.evaluate(jet, ["exact"], handling_qualities=spec)
    hq = rep["handling_qualities"]
    assert hq is not None
    req = next(r for r in hq["dutch_roll"]["exact"]["requirements"]
               if r["quantity"] == "damping_ratio")  # fmt: skip
    target = float(req["minimum"][0]) * 1.001  # just inside Level 1
    print(
        f"jet: zeta = {rep['methods']['exact']['damping_ratio']:.4f}, Level "
        f"{hq['dutch_roll']['exact']['level']}, Level 1 needs zeta >= {req['minimum'][0]:.4f}"
    )
    ac = {**jet, "derivatives": dict(jet["derivatives"])}
    for k in range(20):
        zeta, dzeta, level = _step(ac)
        print(f"  step {k}: Cn_rbar = {ac['derivatives']['Cn_rbar']:.5f}  zeta = {zeta:.5f}  "
              f"d zeta/d Cn_rbar = {dzeta:.4f}  Level {level}")  # fmt: skip
        if abs(zeta - target) < 1e-6:
            break
        ac["derivatives"]["Cn_rbar"] += (target - zeta) / dzeta
    base = jet["derivatives"]["Cn_rbar"]
    print(
        f"C_n,rbar {base} -> {ac['derivatives']['Cn_rbar']:.5f} "
        f"({ac['derivatives']['Cn_rbar'] - base:+.5f}): Level {level} in {CALLS} calls "
        "(values and gradients together; central differences would take 3 calls a step)"
    )


if __name__ == "__main__":
    main()
