"""Contract fuzzing: schemathesis generates requests from the committed ``openapi/openapi.json``,
valid ones and invalid ones, and sends them to the app in process (ASGI, no server).

Every response must be no server error, have a documented status and content type, conform to
its documented schema, and every 4xx must be an RFC 9457 problem that leaks nothing.

Two checks of schemathesis's defaults are left out where the contract deliberately differs:

* ``positive_data_acceptance`` is replaced by :func:`accepted_but_for_domain_rules`: the
  schema states the exactly-one rules (``oneOf``), but JSON Schema cannot state drcore's domain
  rules (``DOMAIN_RULES``: the altitude range, the inertia coupling, a mass or ratios that
  overflow, equal column lengths, columns of no aircraft, a swept value outside its input's
  domain, a flight phase of Category A, alpha_deg with body axes, a derivative and its AVL
  alias) nor the configured limits (413), so a schema-valid request may get a 422 naming one
  of those and nothing else (and a 404 for an example id that does not exist);
* ``negative_data_rejection`` on ``POST /v1/dutch-roll/batch``: a batch with an invalid aircraft
  is answered 200 with a problem in that aircraft's place, as API.md requires.

Bounded so that it takes well under a minute on two cores: ``MAX_EXAMPLES`` per operation and
mode (``FUZZ_EXAMPLES=1000`` for a deeper run), derandomized in CI (``CI=true``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import orjson
import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.specs.openapi.checks import negative_data_rejection, positive_data_acceptance

import drcore
from service.config import Settings
from service.main import create_app

COMMITTED = Path(__file__).resolve().parents[2] / "openapi" / "openapi.json"
MAX_EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "60"))
KEY = "fuzz-key-0123456789"
LEAKS = ("Traceback", 'File "', "site-packages", "/work/", "\\n  ")

_CI = bool(os.environ.get("CI"))


def problem_documents(ctx: Any, response: Any, case: Any) -> bool | None:
    """Every 4xx and 5xx is ``application/problem+json`` with the RFC 9457 members, and its
    text names no trace, file or version (the request's own path values aside)."""
    status = response.status_code
    if status < 400:
        return None
    ctype = response.headers.get("content-type", [""])[0]
    assert ctype == "application/problem+json", f"{status} sent as {ctype!r}"
    body = orjson.loads(response.content)
    assert {"type", "title", "status", "detail", "errors"} <= set(body), body
    assert body["status"] == status
    assert all(isinstance(e, dict) and set(e) == {"loc", "msg"} for e in body["errors"]), body
    text = response.content.decode()
    for value in (case.path_parameters or {}).values():  # echoed back in a 404's detail
        text = text.replace(str(value)[:37], "")
    for leak in (*LEAKS, drcore.__version__):
        assert leak not in text, (leak, body)
    return True


DOMAIN_RULES = (
    "standard atmosphere's range",
    "smaller in magnitude than sqrt(ixx * izz)",
    "a value giving a finite mass",
    "dimensionless ratios and time scale",
    "like the other columns",  # a column of another length
    "must be at least one aircraft",  # columns whose arrays are all empty (scalars beside them)
    "Parameter 'values' must be",
    "must be given only with category 'A'",
    "a duration over which the response stays finite",
    "or its AVL alias",
    "given only with inertia_axes 'body'",
    "the trim angle of attack in degrees, with inertia_axes 'body'",
    "are Category A phases",
    "'jacobian' belongs to the columnar form",
    "): at least one",  # a control input or transfer function of a control with no derivatives
    "absent for a step",  # a step input's width_s
    # A requirement set's rules must cover every class and category, and no Level may ask
    # more than a better one (drcore.standards): rules JSON Schema cannot state.
    # A column's rows: the columns state finite numbers only (each row's value is drcore's to
    # check; the batch answers a bad row as a row error, its chart leaves it out, and a 422 only
    # when every row is bad).
    "must be a finite number > 0",
    "a rule for every class and category",
    "at a worse Level",
    "given only in a rule of Category 'A' alone",
    # The yaw damper's: the rudder's C_n,dr given and non-zero, a Level's class and category,
    # the gain inside its range and the range's ends in order.
    "the yaw damper moves the rudder",
    "given with target.level",
    "within gain_range",
    "Parameter 'gain_range.1' must be",
    "'jacobian' adds columns to the exact and improved answers",
    # A d_<quantity>_d_<input> in fields: only in the columnar form, with its input in jacobian.
    "is a column of the columnar form's 'jacobian'",
    "column of an input 'jacobian' lists",
    # The uncertainty request's distributions and correlation (drcore.uncertainty).
    "greater than low",
    "relative to a non-zero value",
    "an input the aircraft gives",
    "a pair of the uncertain inputs",
    "a key 'a,b' naming two uncertain inputs",
    "two different inputs",
    "each pair once",
    "matrix (the uncertain inputs in the order given)",
    "matrix of numbers (the uncertain inputs in the order given)",
    "a symmetric matrix",
    "1 on the diagonal",
    "a positive semi-definite matrix",
    "whose inertias are in stability axes",
    "bounds a float can hold",
)
"""The phrases of the 422s a schema-valid request may get (drcore's domain rules)."""


def accepted_but_for_domain_rules(ctx: Any, response: Any, case: Any) -> bool | None:
    """A request generated as schema-valid is answered, or refused (413 or 422) only for a
    limit or for a domain rule the schema cannot state."""
    if case.meta is None or not case.meta.generation.mode.is_positive:
        return None
    status = response.status_code
    if status == 422:
        body = orjson.loads(response.content)
        msgs = [e["msg"] for e in body["errors"]] or [body["detail"]]
        unexplained = [m for m in msgs if not any(rule in m for rule in DOMAIN_RULES)]
        assert not unexplained, f"a schema-valid request refused: {unexplained}"
    else:
        # 404: an example id that does not exist (the ids are data, not schema).
        assert status < 400 or status in (401, 404, 413), f"a schema-valid request got {status}"
    return True


def _schema(**overrides: Any) -> Any:
    schema = schemathesis.openapi.from_path(COMMITTED)
    schema.app = create_app(Settings(**overrides))
    schema.config.generation.update(
        modes=["positive", "negative"], max_examples=MAX_EXAMPLES, deterministic=_CI
    )
    return schema


FUZZ_MAX_SAMPLES = 200
"""The uncertainty operation's sample limit here: a schema-valid request may ask for up to the
default limit's million samples (seconds each); above this it is a quick 413."""
open_schema = _schema(max_samples=FUZZ_MAX_SAMPLES)
keyed_schema = _schema(api_keys=[KEY], max_samples=FUZZ_MAX_SAMPLES)

_SETTINGS = settings(
    max_examples=MAX_EXAMPLES,
    deadline=None,
    derandomize=_CI,
    database=None,
    suppress_health_check=list(HealthCheck),
)


def _excluded(case: Any) -> list[Any]:
    excluded = [positive_data_acceptance]
    if case.operation.path == "/v1/dutch-roll/batch":
        excluded.append(negative_data_rejection)
    return excluded


@open_schema.parametrize()
@_SETTINGS
def test_the_contract_holds_under_fuzzing(case: Any) -> None:
    case.call_and_validate(
        excluded_checks=_excluded(case),
        additional_checks=[problem_documents, accepted_but_for_domain_rules],
    )


@keyed_schema.parametrize()
@_SETTINGS
@pytest.mark.parametrize("header", ["authorization", "x-api-key"])
def test_the_contract_holds_with_api_keys(case: Any, header: str) -> None:
    value = f"Bearer {KEY}" if header == "authorization" else KEY
    case.call_and_validate(
        headers={header: value},
        excluded_checks=_excluded(case),
        additional_checks=[problem_documents],
    )
