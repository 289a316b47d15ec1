"""The single-aircraft shortcut (orjson and drcore's fast path) against the schema's validation:
it may answer only what the schema accepts, and then exactly what the schema path answers."""

from __future__ import annotations

import copy
import json
from typing import Any

import orjson
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

import drcore
from service.routes import dutch_roll

EXAMPLES = drcore.examples()
TOP = ["name", "units", "wing_area", "span", "weight", "mass", "ixx", "izz", "ixz", "airspeed",
       "density", "altitude", "gravity", "methods", "extra", "derivatives"]  # fmt: skip
DERIVS = [*EXAMPLES["jet-transport"]["derivatives"], "Cx"]

VALUES = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False, width=64),
    st.floats(min_value=1e-3, max_value=1e6),
    st.integers(-(2**60), 2**60),
    st.sampled_from([0, 0.0, -1.0, 1, True, False, None, "1.0", "si", "imperial", [], {}, [1.0],
                     ["exact"], ["full", "exact"], ["nope"], 35000.0, 1e308, -5e-324]),
)  # fmt: skip
CHANGE = st.one_of(st.just("delete"), VALUES)


def schema_report(body: bytes) -> Any:
    try:
        data = dutch_roll._REQUEST.validate_json(body)
    except ValidationError:
        return "refused"
    methods = data.pop("methods")
    try:
        return drcore.evaluate(data, methods)
    except drcore.InputError:
        return "refused"


def mutate(base: dict[str, Any], top: dict[str, Any], derivs: dict[str, Any]) -> dict[str, Any]:
    # Values are copied: the strategy's [] and {} are shared between examples, and setting a
    # derivative inside a "derivatives" that is one of them would change it, or nest it in
    # itself.
    out = {**base, "derivatives": dict(base["derivatives"])}
    for key, value in top.items():
        if value == "delete":
            out.pop(key, None)
        else:
            out[key] = copy.deepcopy(value)
    if isinstance(out.get("derivatives"), dict):
        for key, value in derivs.items():
            if value == "delete":
                out["derivatives"].pop(key, None)
            else:
                out["derivatives"][key] = copy.deepcopy(value)
    return out


@settings(max_examples=600, deadline=None)
@given(
    example=st.sampled_from(sorted(EXAMPLES)),
    top=st.dictionaries(st.sampled_from(TOP), CHANGE, max_size=3),
    derivs=st.dictionaries(st.sampled_from(DERIVS), CHANGE, max_size=2),
)
def test_plain_answers_only_what_the_schema_accepts(
    example: str, top: dict[str, Any], derivs: dict[str, Any]
) -> None:
    body = json.dumps(mutate(EXAMPLES[example], top, derivs)).encode()
    fast = dutch_roll._plain(body)
    if fast is None:
        return
    want = schema_report(body)
    assert want != "refused", body
    assert orjson.dumps(fast) == orjson.dumps(want)


@pytest.mark.parametrize(
    "body",
    [b"", b"[]", b"null", b'{"derivatives": 1}', b"{", b'{"methods": "exact"}', b"\xff"],
)
def test_plain_declines_what_is_not_plainly_a_request(body: bytes) -> None:
    assert dutch_roll._plain(body) is None


def test_plain_serves_the_examples() -> None:
    for name, ac in EXAMPLES.items():
        body = json.dumps({**ac, "methods": ["exact", "improved"]}).encode()
        fast = dutch_roll._plain(body)
        assert fast is not None, name
        assert orjson.dumps(fast) == orjson.dumps(schema_report(body))
