"""The request envelopes' own rules, beside what each field's type says: which of a batch's
two forms, and which options belong to which. An aircraft's cross-field rules (one of each
pair, the inertia bound...) and the columns' (a required field, one length) are drcore's,
checked once there (:mod:`drcore.inputs`); its InputError is a 422 at the field
(:mod:`service.errors`)."""

from typing import Any

from pydantic import ValidationError
from pydantic_core import InitErrorDetails, PydanticCustomError

from drcore.report.table import jacobian_names

__all__ = ["batch_rules", "custom_error"]

_SENSITIVE = frozenset(("exact", "improved"))  # the methods with a jacobian
_JACOBIAN = frozenset(jacobian_names())


def custom_error(
    loc: tuple[str | int, ...], code: str, message: str, value: Any
) -> InitErrorDetails:
    return InitErrorDetails(type=PydanticCustomError(code, message), loc=loc, input=value)


def batch_rules(data: Any) -> Any:
    # After the TypedDict's own validation, not around it: a wrap validator would have the JSON
    # turned into Python objects first and then validated from them (for 10,000 aircraft, some
    # 40% more time than validating the JSON directly).
    problems: list[InitErrorDetails] = []
    if ("aircraft" in data) == ("columns" in data):
        got = "both" if "aircraft" in data else "neither"
        message = f"Give exactly one of 'aircraft' or 'columns'; got {got}."
        problems.append(custom_error((), "exactly_one", message, None))
    elif "columns" in data:
        # The columns' own rules (a required field, one of each pair, one length) are
        # drcore's, checked once there: its InputError is a 422 at the column.
        if "units" not in data:
            problems.append(InitErrorDetails(type="missing", loc=("units",), input=data))
        methods = data.get("methods")
        if "jacobian" in data and methods is not None and not _SENSITIVE & set(methods):
            # An option that would change nothing is refused, not ignored.
            message = (
                "'jacobian' adds columns to the exact and improved answers; methods has "
                f"neither (got {', '.join(methods)})."
            )
            problems.append(custom_error(("jacobian",), "jacobian_without_method", message, None))
    elif "jacobian" in data:
        message = "'jacobian' belongs to the columnar form; use /v1/dutch-roll/sensitivity."
        problems.append(custom_error(("jacobian",), "jacobian_columns_only", message, None))
    elif "units" in data:
        message = "'units' belongs to the columnar form; each aircraft gives its own units."
        problems.append(custom_error(("units",), "units_per_aircraft", message, data["units"]))
    if "columns" not in data:
        for i, name in enumerate(data.get("fields", ())):
            if name in _JACOBIAN:
                message = (
                    f"{name!r} is a column of the columnar form's 'jacobian'; the reports have "
                    "no such field (their sensitivities: /v1/dutch-roll/sensitivity)."
                )
                problems.append(custom_error(("fields", i), "jacobian_columns_only", message, name))
    if problems:
        raise ValidationError.from_exception_data("BatchRequest", problems)
    return data
