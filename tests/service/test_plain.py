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


def apply(target: dict[str, Any], changes: dict[str, Any]) -> None:
    """Each change deletes its key ("delete") or sets a copy of its value: the strategy's []
    and {} are shared between examples, and setting a key inside one of them would change it,
    or nest it in itself."""
    for key, value in changes.items():
        if isinstance(value, str) and value == "delete":
            target.pop(key, None)
        else:
            target[key] = copy.deepcopy(value)


def mutate(base: dict[str, Any], top: dict[str, Any], derivs: dict[str, Any]) -> dict[str, Any]:
    out = {**base, "derivatives": dict(base["derivatives"])}
    apply(out, top)
    if isinstance(out.get("derivatives"), dict):
        apply(out["derivatives"], derivs)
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


# The batch: orjson's parse of a plainly shaped envelope (``_plain_envelope``) against the
# schema's, over mutated columnar and row bodies. The answer must be the same: the same bytes,
# or the same problem, or the same drcore error.

JET = EXAMPLES["jet-transport"]
COLUMN_FIELDS = sorted(dutch_roll._COLUMN_FIELDS)


def _columns_body(n: int) -> dict[str, Any]:
    flat = {k: v for k, v in JET.items() if k not in ("name", "units", "derivatives")}
    flat |= JET["derivatives"]
    cols = {k: [v] * n for k, v in flat.items()}
    cols["span"] = [JET["span"] * (1.0 + 0.1 * i) for i in range(n)]
    return {"columns": cols, "units": "imperial"}


ENVELOPE = ["columns", "units", "methods", "aircraft", "extra"]
ENTRY = st.tuples(st.integers(0, 3), VALUES)  # one entry of the column
# Mostly single entries, which keep the envelope plain; the other changes mostly decline it.
_OTHER_CHANGES = (st.just("delete"), VALUES, st.lists(VALUES, max_size=4))
COLUMN_CHANGE = st.integers(0, 8).flatmap(lambda k: ENTRY if k < 6 else _OTHER_CHANGES[k - 6])
# The envelope mostly left alone, so that most bodies reach drcore by one path or the other.
_ENVELOPE_CHANGES = st.dictionaries(st.sampled_from(ENVELOPE), CHANGE, max_size=2)
ENVELOPE_CHANGE = st.integers(0, 3).flatmap(lambda k: st.just({}) if k < 3 else _ENVELOPE_CHANGES)


def _mutate_columns(
    body: dict[str, Any], top: dict[str, Any], cols: dict[str, Any]
) -> dict[str, Any]:
    out = {**body, "columns": dict(body["columns"])}
    apply(out, top)
    if isinstance(out.get("columns"), dict):
        columns = out["columns"]
        for key, change in cols.items():
            if isinstance(change, tuple):  # one entry of the column, where it has that entry
                i, value = change
                column = columns.get(key)
                if isinstance(column, list) and i < len(column):
                    columns[key] = [*column[:i], copy.deepcopy(value), *column[i + 1 :]]
        apply(columns, {k: v for k, v in cols.items() if not isinstance(v, tuple)})
    return out


def batch_answer(body: bytes, plain: bool) -> Any:
    """What ``_batch`` answers: the response's bytes, the problem, or drcore's error."""
    from starlette.datastructures import State

    from service.errors import ProblemException

    with pytest.MonkeyPatch.context() as mp:
        if not plain:
            mp.setattr(dutch_roll, "_plain_envelope", lambda body: None)
        try:
            response = dutch_roll._batch(body, 100, State())
        except ProblemException as exc:
            return ("problem", exc.problem)
        except drcore.InputError as exc:
            return ("input", str(exc), exc.param, exc.index)
    return ("ok", bytes(response.body))


@settings(max_examples=400, deadline=None)
@given(
    n=st.integers(1, 3),
    top=ENVELOPE_CHANGE,
    cols=st.dictionaries(st.sampled_from([*COLUMN_FIELDS, "colour"]), COLUMN_CHANGE, max_size=3),
)
def test_plain_columns_answer_as_the_schema_does(
    n: int, top: dict[str, Any], cols: dict[str, Any]
) -> None:
    body = json.dumps(_mutate_columns(_columns_body(n), top, cols)).encode()
    assert batch_answer(body, plain=True) == batch_answer(body, plain=False), body


@settings(max_examples=200, deadline=None)
@given(
    top=ENVELOPE_CHANGE,
    change=st.dictionaries(st.sampled_from(TOP), CHANGE, max_size=2),
    derivs=st.dictionaries(st.sampled_from(DERIVS), CHANGE, max_size=1),
)
def test_plain_rows_answer_as_the_schema_does(
    top: dict[str, Any], change: dict[str, Any], derivs: dict[str, Any]
) -> None:
    rows = [JET, mutate(JET, change, derivs), EXAMPLES["light-airplane"]]
    envelope: dict[str, Any] = {"aircraft": rows}
    apply(envelope, top)
    body = json.dumps(envelope).encode()
    assert batch_answer(body, plain=True) == batch_answer(body, plain=False), body


def test_plain_columns_skip_the_schema(monkeypatch: pytest.MonkeyPatch) -> None:
    """A valid columnar body is answered without the schema's parse (which was a fifth of its
    time); one with a bad value is answered by the schema, with its message."""
    body = json.dumps(_columns_body(3)).encode()
    want = batch_answer(body, plain=False)
    assert want[0] == "ok"

    def no_schema(adapter: Any, body: bytes) -> Any:
        raise AssertionError("the schema parsed a plain body")

    monkeypatch.setattr(dutch_roll, "_parse", no_schema)
    assert batch_answer(body, plain=True) == want
    bad = _columns_body(3)
    bad["columns"]["span"][1] = True
    with pytest.raises(AssertionError, match="the schema parsed"):
        batch_answer(json.dumps(bad).encode(), plain=True)


def _with_nulls(change: str) -> dict[str, Any]:
    body = _columns_body(2)
    cols = body["columns"]
    if change == "weight/mass":  # each row gives one of the two, the other null
        cols["mass"] = [None, cols["weight"][1] / 32.174]
        cols["weight"] = [cols["weight"][0], None]
    else:
        cols[change] = [None, cols.get(change, [0.0, 0.0])[1] if change != "gravity" else 32.2]
    return body


@pytest.mark.parametrize("change", ["ixz", "CY_pbar", "gravity", "weight/mass", "span"])
def test_plain_columns_refuse_nulls_as_the_schema_does(change: str) -> None:
    """drcore reads None in a list as "not given"; the contract's columns hold numbers only,
    and the plain path must not answer what the schema refuses (found in review)."""
    body = json.dumps(_with_nulls(change)).encode()
    assert dutch_roll._plain_envelope(body) is not None
    want = batch_answer(body, plain=False)
    assert want[0] == "problem" and want[1]["status"] == 422
    assert batch_answer(body, plain=True) == want
