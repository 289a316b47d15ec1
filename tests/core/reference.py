"""An independent reference for the core tests: the paper's matrices built here from the raw
inputs (not through drcore.ratios) and solved with scipy; and small helpers."""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg

G = {"imperial": 32.174, "si": 9.80665}


def reference_matrices(ac: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """(A, M) of the full lateral model, M x^ = A x, from the SPEC's equations directly."""
    d = ac["derivatives"]
    g = ac.get("gravity") or G[ac["units"]]
    m = ac["mass"] if "mass" in ac else ac["weight"] / g
    rho, s, b, v = ac["density"], ac["wing_area"], ac["span"], ac["airspeed"]
    side = rho * s * b / (4 * m)
    roll = rho * s * b**3 / (8 * ac["ixx"])
    yaw = rho * s * b**3 / (8 * ac["izz"])
    a = np.zeros((6, 6))
    a[0, :] = [
        side * d["CY_beta"],
        side * d.get("CY_pbar", 0.0),
        side * d["CY_rbar"] - 1,
        0,
        g * b / (2 * v * v),
        0,
    ]
    a[1, :3] = [roll * d["Cl_beta"], roll * d["Cl_pbar"], roll * d["Cl_rbar"]]
    a[2, :3] = [yaw * d["Cn_beta"], yaw * d["Cn_pbar"], yaw * d["Cn_rbar"]]
    a[3, 0] = a[3, 5] = 1
    a[4, 1] = 1
    a[5, 2] = 1
    mm = np.eye(6)
    ixz = ac.get("ixz", 0.0)
    mm[1, 2] = -ixz / ac["ixx"]
    mm[2, 1] = -ixz / ac["izz"]
    return a, mm


def reference_roots(ac: dict[str, Any], full: bool = False) -> np.ndarray:
    """All six roots by scipy (generalized eigenproblem for the full model)."""
    a, mm = reference_matrices(ac)
    if not full:
        a[0, 1] = 0.0
        return scipy.linalg.eigvals(a)
    return scipy.linalg.eigvals(a, mm)


def nearest(roots: np.ndarray, z: complex) -> complex:
    return complex(roots[np.argmin(np.abs(roots - z))])


def as_complex(d: dict[str, float]) -> complex:
    return complex(d["re"], d["im"])


def eigenvector(mode: dict[str, Any]) -> np.ndarray:
    v = mode["eigenvector"]
    return np.array([as_complex(v[s]) for s in ("beta", "pbar", "rbar", "xi", "phi", "psi")])


def assert_finite_report(obj: Any) -> None:
    """No NaN or infinity anywhere in a report."""
    if isinstance(obj, dict):
        for value in obj.values():
            assert_finite_report(value)
    elif isinstance(obj, list):
        for value in obj:
            assert_finite_report(value)
    elif isinstance(obj, float):
        assert np.isfinite(obj), obj


def with_derivs(ac: dict[str, Any], **derivs: float) -> dict[str, Any]:
    out = dict(ac)
    out["derivatives"] = {**ac["derivatives"], **derivs}
    return out


RANGES = {
    "CY_beta": (-1.2, -0.1),
    "CY_pbar": (-0.2, 0.2),
    "CY_rbar": (0.0, 0.5),
    "Cl_beta": (-0.4, 0.05),
    "Cl_pbar": (-0.8, -0.02),
    "Cl_rbar": (0.0, 0.4),
    "Cn_beta": (-0.05, 0.3),
    "Cn_pbar": (-0.15, 0.05),
    "Cn_rbar": (-0.4, -0.02),
}


def random_columns(n: int, seed: int = 0, ixz: bool = False) -> dict[str, np.ndarray]:
    """A wide random fleet around the paper's two aircraft, in imperial units: geometry, mass,
    inertia and flight condition scaled log-uniformly by e^(+-0.7), derivatives uniform over
    RANGES (which reach low roll damping, directional instability and coupled roll-spiral)."""
    import drcore

    rng = np.random.default_rng(seed)
    bases = list(drcore.examples().values())
    pick = rng.integers(0, len(bases), n)
    cols: dict[str, np.ndarray] = {}
    for key in ("wing_area", "span", "weight", "ixx", "izz", "airspeed", "density"):
        base = np.array([b[key] for b in bases])[pick]
        cols[key] = base * np.exp(rng.uniform(-0.7, 0.7, n))
    for key, (lo, hi) in RANGES.items():
        cols[key] = rng.uniform(lo, hi, n)
    if ixz:
        cols["ixz"] = rng.uniform(-0.3, 0.3, n) * np.sqrt(cols["ixx"] * cols["izz"])
    else:
        cols["CY_pbar"] = np.zeros(n)
    return cols


def degenerate_columns(n: int, seed: int = 0, ixz: bool = False) -> dict[str, np.ndarray]:
    """:func:`random_columns` with rows that take the degenerate paths by construction: each
    is an exact identity of the inputs, which drcore decides against the size of its terms
    (drcore.physics.modes.ROUNDING, ZERO_ROOT), so that it holds on every machine:

    - rows 0 mod 10, C_n,beta = C_n,rbar = 0: the traditional roots are R_Y,beta and 0 (its
      root 0 has no eigenvector); Eq. 1's constant term R_lb R_nr - R_lr R_nb vanishes, so that
      exact (and full, whose primed ratios keep the identity) has a zero root;
    - rows 1 mod 10, C_l,beta = C_l,rbar = C_n,beta = C_Y,rbar = 0: R_Ds = R_Dc = R_Dp = 0, the
      traditional and improved roots are R_Y,beta and R_n,rbar, real; where R_n,rbar is the
      larger, lambda - R_n,rbar (traditional's Rz, improved's D) vanishes: no eigenvector;
    - rows 2 mod 10, C_n,beta = C_l,rbar = C_n,rbar = C_Y,pbar = 0: a zero root again, which
      exact and full identify as the Dutch roll's where the other root of the pair is negative.
    """
    cols = random_columns(n, seed=seed, ixz=ixz)
    for k in ("Cn_beta", "Cn_rbar"):
        cols[k][0::10] = 0.0
    for k in ("Cl_beta", "Cl_rbar", "Cn_beta", "CY_rbar"):
        cols[k][1::10] = 0.0
    for k in ("Cn_beta", "Cl_rbar", "Cn_rbar", "CY_pbar"):
        cols[k][2::10] = 0.0
    return cols


def row(cols: dict[str, np.ndarray], i: int, units: str = "imperial") -> dict[str, Any]:
    """Row i of columns, in the contract's request shape."""
    derivs = {k: float(v[i]) for k, v in cols.items() if k.startswith("C")}
    top = {k: float(v[i]) for k, v in cols.items() if not k.startswith("C")}
    return {"units": units, **top, "derivatives": derivs}
