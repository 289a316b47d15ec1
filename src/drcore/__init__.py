"""drcore: the Dutch-roll mode of an aircraft, computed three ways.

The exact linearized lateral eigenproblem, the traditional sideslip-yaw approximation, and
W. F. Phillips' improved closed-form approximation ("Improved Closed-Form Approximation for Dutch
Roll", Journal of Aircraft 37(3), 2000), plus the full lateral model with I_xz and C_Y,pbar.

Examples
--------
>>> import drcore
>>> rep = drcore.evaluate(drcore.examples()["jet-transport"])
>>> ev = rep["methods"]["exact"]["eigenvalue"]
>>> round(ev["re"], 5), round(ev["im"], 5)
(-0.00963, 0.11127)
"""

from drcore.controls import transfer_functions, transfer_functions_columns
from drcore.design import requirements
from drcore.errors import DrcoreError, InputError
from drcore.evaluate import (
    SWEEP_PARAMETERS,
    evaluate,
    evaluate_batch,
    evaluate_batch_blocks,
    evaluate_columns,
    mode_shape,
    response,
    sensitivity,
    sweep,
    warmup,
)
from drcore.examples import examples
from drcore.inputs import Aircraft
from drcore.outputs import DEFAULT_METHODS, METHODS, WARNING_CODES
from drcore.uncertainty import uncertainty
from drcore.yaw_damper import yaw_damper, yaw_damper_columns

__all__ = [
    "DEFAULT_METHODS",
    "METHODS",
    "SWEEP_PARAMETERS",
    "WARNING_CODES",
    "Aircraft",
    "DrcoreError",
    "InputError",
    "evaluate",
    "evaluate_batch",
    "evaluate_batch_blocks",
    "evaluate_columns",
    "examples",
    "mode_shape",
    "requirements",
    "response",
    "sensitivity",
    "sweep",
    "transfer_functions",
    "transfer_functions_columns",
    "uncertainty",
    "warmup",
    "yaw_damper",
    "yaw_damper_columns",
]

__version__ = "1.1.0"
