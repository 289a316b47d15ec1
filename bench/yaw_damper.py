"""The yaw damper measured (docs/controls.md): the paper's jet brought to Level 1 for Class III,
Category B, the gain checked by numpy's eigenvalues of the closed loop built here from the raw
inputs (SPEC sections 1 and 10, independently of drcore), and the time of one aircraft and of a
fleet's gains in one call.

    PYTHONPATH=src python bench/yaw_damper.py
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

import drcore
from drcore.examples import CONTROL_DERIVATIVES

G = 32.174


def closed_loop(ac: dict[str, Any], k: float, tau: float | None) -> np.ndarray:
    """Eq. 1 with the rudder (SPEC section 10), in seconds over (beta, p, r, phi[, w])."""
    d = ac["derivatives"]
    m = ac["weight"] / G
    rho, s, b, v = ac["density"], ac["wing_area"], ac["span"], ac["airspeed"]
    side, lat = rho * s * b / (4 * m), rho * s * b**3 / 8
    roll, yaw = lat / ac["ixx"], lat / ac["izz"]
    ts = b / (2 * v)
    # Dimensionless (beta, pbar, rbar, phi), then seconds: d/dt = d/dtau / ts, p = pbar / ts.
    a = np.array([
        [side * d["CY_beta"], 0.0, side * d["CY_rbar"] - 1.0, G * b / (2 * v * v)],
        [roll * d["Cl_beta"], roll * d["Cl_pbar"], roll * d["Cl_rbar"], 0.0],
        [yaw * d["Cn_beta"], yaw * d["Cn_pbar"], yaw * d["Cn_rbar"], 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ])  # fmt: skip
    bu = np.array([side * d["CY_dr"], roll * d["Cl_dr"], yaw * d["Cn_dr"], 0.0])
    t = np.diag([1.0, ts, ts, 1.0])
    a_s = np.linalg.inv(t) @ a @ t / ts
    b_s = np.linalg.inv(t) @ bu / ts * -np.sign(d["Cn_dr"])
    if tau is None:
        return a_s + k * np.outer(b_s, [0, 0, 1, 0])
    out = np.zeros((5, 5))
    out[:4, :4] = a_s + k * np.outer(b_s, [0, 0, 1, 0])
    out[:4, 4] = -k * b_s
    out[4, 2], out[4, 4] = 1 / tau, -1 / tau
    return out


def dutch(ac: dict[str, Any], k: float, tau: float | None, near: complex) -> tuple[float, ...]:
    w, vec = np.linalg.eig(closed_loop(ac, k, tau))
    j = int(np.argmin(np.abs(w - near)))
    lam = w[j]
    return -lam.real / abs(lam), abs(lam), abs(vec[3, j] / vec[0, j])


def level1_iii_b(zeta: float, wn: float, phib: float) -> bool:
    """Table VI, Level 1, Class III, Category B (SPEC section 6), read here."""
    x = wn * wn * phib
    zw = 0.15 + (0.014 * (x - 20.0) if x > 20.0 else 0.0)
    return zeta >= min(max(0.08, zw / wn), 0.7) and wn >= 0.4


def main() -> None:
    jet = drcore.examples()["jet-transport"]
    jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    hq = {"class": "III", "category": "B"}
    for tau in (None, 2.0, 1.0):
        res = drcore.yaw_damper(jet, target={"level": 1}, washout_s=tau, handling_qualities=hq)
        k = res["gain"]
        dr = res["dutch_roll"]
        near = complex(dr["eigenvalue_per_s"]["re"], dr["eigenvalue_per_s"]["im"])
        z, wn, phib = dutch(jet, k, tau, near)
        below = dutch(jet, k * (1 - 1e-7), tau, near)
        ol = res["open_loop"]["dutch_roll"]
        print(f"washout {tau} s: open loop zeta {ol['damping_ratio']:.4f} wn "
              f"{ol['natural_frequency_rad_s']:.4f} rad/s Level "
              f"{res['open_loop']['levels']['dutch_roll']}; K = {k:.6g} s: zeta "
              f"{dr['damping_ratio']:.6f} wn {dr['natural_frequency_rad_s']:.6f} zeta*wn "
              f"{dr['damping_ratio'] * dr['natural_frequency_rad_s']:.6f} Level "
              f"{res['levels']['dutch_roll']}; numpy: zeta {z:.6f} wn {wn:.6f} |phi/beta| "
              f"{phib:.4f} Level 1 {level1_iii_b(z, wn, phib)}, at K(1 - 1e-7) "
              f"{level1_iii_b(*below)}")  # fmt: skip
    t0 = time.perf_counter()
    reps = 50
    for _ in range(reps):
        drcore.yaw_damper(jet, target={"level": 1}, washout_s=2.0, handling_qualities=hq)
    ms = (time.perf_counter() - t0) / reps * 1e3
    print(f"one aircraft, Level 1 target, 51-point scan: {ms:.2f} ms")
    cols: dict[str, Any] = {
        k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")
    }
    cols |= jet["derivatives"]
    rng = np.random.default_rng(0)
    for n in (1000, 10000):
        c = dict(cols)
        c["Cn_dr"] = -rng.uniform(0.03, 0.2, n)
        c["Cn_beta"] = rng.uniform(0.08, 0.2, n)
        c["Cl_pbar"] = rng.uniform(-0.5, -0.2, n)
        t0 = time.perf_counter()
        out = drcore.yaw_damper_columns(c, target={"level": 1}, washout_s=2.0,
                                        handling_qualities=hq)  # fmt: skip
        dt = time.perf_counter() - t0
        found = int(np.isfinite(out["gain"]).sum())
        print(f"fleet of {n}: {dt:.2f} s ({dt / n * 1e6:.0f} us a design), {found} gains found, "
              f"median {np.nanmedian(out['gain']):.4g} s")  # fmt: skip


if __name__ == "__main__":
    main()
