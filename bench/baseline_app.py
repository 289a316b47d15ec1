"""The afternoon baseline the performance issue measures against, and a bare echo endpoint.

A FastAPI app with default settings: the body parsed by FastAPI as a list of pydantic models,
each aircraft solved with ``numpy.linalg.eigvals`` in a Python loop, only the eigenvalue
returned. ``POST /echo`` returns the body it was sent, parsed and re-serialized the FastAPI
default way. Serve with ``python -m uvicorn bench.baseline_app:app``.
"""

from __future__ import annotations

import numpy as np
from fastapi import FastAPI
from pydantic import BaseModel

app = FastAPI()


class Derivatives(BaseModel):
    CY_beta: float
    CY_pbar: float = 0.0
    CY_rbar: float
    Cl_beta: float
    Cl_pbar: float
    Cl_rbar: float
    Cn_beta: float
    Cn_pbar: float
    Cn_rbar: float


class Aircraft(BaseModel):
    name: str | None = None
    units: str
    wing_area: float
    span: float
    weight: float | None = None
    mass: float | None = None
    ixx: float
    izz: float
    ixz: float = 0.0
    airspeed: float
    density: float | None = None
    altitude: float | None = None
    gravity: float | None = None
    derivatives: Derivatives


class Batch(BaseModel):
    aircraft: list[Aircraft]
    methods: list[str] | None = None


def _eigenvalue(a: Aircraft) -> dict[str, float]:
    g = a.gravity or (32.174 if a.units == "imperial" else 9.80665)
    m = a.mass if a.mass is not None else (a.weight or 0.0) / g
    rho = a.density or 0.0
    d = a.derivatives
    side = rho * a.wing_area * a.span / (4 * m)
    roll = rho * a.wing_area * a.span**3 / (8 * a.ixx)
    yaw = rho * a.wing_area * a.span**3 / (8 * a.izz)
    mat = np.array(
        [
            [side * d.CY_beta, 0, side * d.CY_rbar - 1, 0, g * a.span / (2 * a.airspeed**2), 0],
            [roll * d.Cl_beta, roll * d.Cl_pbar, roll * d.Cl_rbar, 0, 0, 0],
            [yaw * d.Cn_beta, yaw * d.Cn_pbar, yaw * d.Cn_rbar, 0, 0, 0],
            [1, 0, 0, 0, 0, 1],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 1, 0, 0, 0],
        ]
    )
    w = np.linalg.eigvals(mat)
    z = w[np.argmax(w.imag)]
    return {"re": float(z.real), "im": float(z.imag)}


@app.post("/v1/dutch-roll/batch")
def batch(body: Batch) -> dict[str, list[dict[str, dict[str, float]]]]:
    return {"results": [{"eigenvalue": _eigenvalue(a)} for a in body.aircraft]}


@app.post("/echo")
async def echo(body: dict) -> dict:  # type: ignore[type-arg]
    return body
