"""drcore's entry points over HTTP: :class:`Client` and :class:`AsyncClient` (httpx).

They mirror the library so that code moves between in-process and remote by changing one
line::

    import drcore
    from drcore.client import Client

    engine = drcore                                  # in process
    engine = Client("http://drcore.internal:8000")  # the service, same calls

    engine.evaluate(aircraft)                        # a report dict
    engine.evaluate_batch(list_of_aircraft)          # a list of reports
    engine.evaluate_columns(columns, "imperial")     # {method: {field: array}}, masked
    engine.sweep(aircraft, "ixx", values)
    engine.sensitivity(aircraft, ["Cn_beta"])
    engine.mode_shape(aircraft), engine.response(aircraft), engine.examples()
    engine.uncertainty(aircraft, hq, {"Cn_beta": {"sd_rel": 0.3}})  # P(Level) by Monte Carlo

Every public function of :mod:`drcore` (``drcore.__all__``) has its twin here, with the same
signature (``tests/core/test_client.py`` walks ``drcore.__all__`` and fails on a missing
or different one), and the same answer: the same dicts, and for columns the same structure,
dtypes and masks (complex ``{"re", "im"}`` pairs become complex arrays, ``null`` a masked
entry, booleans bool arrays, decoded generically so that new columns need no change here).
Beside them, the pictures: :meth:`Client.sweep_svg`, :meth:`Client.mode_shape_svg` and
:meth:`Client.response_svg` return the SVG text of the service's ``/svg`` operations.

A problem from the service raises :class:`ProblemError`, and no answer at all (a refused
connection, a timeout, a reset, after the retries) :class:`TransportError`: both are
:class:`drcore.DrcoreError` (so ``ValueError``, like the library's :class:`drcore.InputError`);
a :class:`TransportError` is a ``ConnectionError`` too.

A columnar or row batch longer than the server's item limit (``max_batch_items``, the server's
default 10,000; a 413 naming a smaller limit lowers it) is split into requests, sent at most
``concurrency`` at a time (threads in :class:`Client`, tasks in :class:`AsyncClient`), spread
round-robin over every base URL given, and joined in order; a problem of one of its aircraft
names the aircraft's place in the whole batch (its ``index``, and in ``errors[].loc``).
``progress=True`` shows such a call's progress as a tqdm bar (``pip install tqdm``). Every
request is retried, with exponential backoff, on a connection error, a timeout and a 503 (or
a proxy's 502 or 504, its word for a connection error behind it): the evaluations are pure,
so a retry is safe; a retry goes to the next base URL, and a base URL that refused a
connection is passed over for ``cooldown`` seconds.

httpx comes with the ``client`` extra (``pip install 'drcore[client]'``, with orjson, which
halves the time of a large columnar call); ``import drcore`` does not import this module.
:meth:`Client.request` posts any JSON body to any path with the same retries and problems.

A new public function of the library gets its twin in three lines: a ``_plan_<name>`` in
``_Base`` (for one request, ``self._plan_single(path, body)``), its method on each client with
the library's signature (``self._run(lambda: self._plan_<name>(...))``), and its calls on the
paper's examples in ``tests/core/test_client.py``'s ``_calls``, which the test compares with
the library's answers.
"""

from __future__ import annotations

import asyncio
import json
import re
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any, Generic, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore import progress as _progress
from drcore.design import DEFAULT_METHODS as REQUIREMENTS_METHODS
from drcore.errors import DrcoreError, InputError
from drcore.evaluate import _check_parameters, _check_sensitive
from drcore.inputs import Aircraft
from drcore.outputs import DEFAULT_METHODS, SENSITIVE, WARNING_CODES, jacobian_columns
from drcore.physics.sensitivity import QUANTITIES as SENSITIVITY_QUANTITIES
from drcore.uncertainty import invalid_samples_warnings
from drcore.yaw_damper import DEFAULT_GAIN_RANGE, GAIN_MAX

try:
    import httpx
except ImportError as exc:  # pragma: no cover - the client extra is not installed
    raise ImportError("drcore.client needs httpx: pip install 'drcore[client]'") from exc

_orjson: ModuleType | None
try:
    import orjson as _orjson  # the client extra's: see _loads and _dumps
except ImportError:  # pragma: no cover - installed without the client extra
    _orjson = None

__all__ = [
    "DEFAULT_COOLDOWN_S",
    "DEFAULT_MAX_BATCH_ITEMS",
    "DEFAULT_MAX_SAMPLES",
    "AsyncClient",
    "Client",
    "ProblemError",
    "TransportError",
]

DEFAULT_MAX_BATCH_ITEMS = 10_000
"""The server's default item limit per batch (``DRCORE_MAX_BATCH_ITEMS``)."""
DEFAULT_MAX_SAMPLES = 1_000_000
"""The server's default Monte Carlo samples per request (``DRCORE_MAX_SAMPLES``): a fleet's
uncertainty is sent in requests of at most this many designs times samples."""
DEFAULT_COOLDOWN_S = 30.0
"""Seconds a base URL that refused a connection is passed over (while another is not)."""

_PREFIX = "/v1/dutch-roll"
_BATCH = f"{_PREFIX}/batch"
_YAW_DAMPER_COLUMNS = f"{_PREFIX}/yaw-damper/columns"
_TRANSFER_COLUMNS = f"{_PREFIX}/transfer-functions/columns"
_CONTROL_COLUMNS = {"aileron": ("CY_da", "Cl_da", "Cn_da"), "rudder": ("CY_dr", "Cl_dr", "Cn_dr")}
"""A control's derivatives: a row has the control when it gives any of them (not None)."""
_EXAMPLES = "/v1/examples"
_SVG = "image/svg+xml"
_UNCERTAINTY = f"{_PREFIX}/uncertainty"
_UNCERTAINTY_COLUMNS = f"{_PREFIX}/uncertainty/columns"
_LIMIT = re.compile(r"at most (\d+) aircraft")
_SAMPLES_LIMIT = re.compile(r"at most (\d+) samples in all")
_AT_INDEX = re.compile(r" at index (\d+) instead\.")
_RETRIED_STATUS = frozenset((502, 503, 504))
_RETRIED = (httpx.NetworkError, httpx.TimeoutException, httpx.RemoteProtocolError)
_REFUSED = (httpx.ConnectError, httpx.ConnectTimeout)
"""No connection made: the replica is passed over for the cool-down."""
T = TypeVar("T")
_clock = time.monotonic
"""The cool-downs' clock."""


class ProblemError(DrcoreError):
    """The service answered a problem (RFC 9457) instead of a result.

    Attributes
    ----------
    status : int
        The HTTP status (422 for invalid input, 413 over a limit, 401, 503...).
    type, title, detail : str
        The problem's fields.
    errors : list of dict
        ``{"loc", "msg"}`` naming each bad field (for an aircraft of a split batch, ``loc``
        names its place in the whole batch).
    index : int or None
        The aircraft's position in the whole batch, for a batch item's problem.
    problem : dict
        The whole problem document.
    """

    def __init__(self, problem: Mapping[str, Any], index: int | None = None) -> None:
        self.problem = dict(problem)
        self.status = int(problem.get("status") or 0)
        self.type = str(problem.get("type", "about:blank"))
        self.title = str(problem.get("title", ""))
        self.detail = str(problem.get("detail", ""))
        self.errors: list[dict[str, Any]] = list(problem.get("errors") or [])
        self.index = index
        where = "" if index is None else f" (aircraft {index})"
        super().__init__(f"{self.status} {self.title}: {self.detail}{where}")


class TransportError(DrcoreError, ConnectionError):
    """No answer from the service: the connection was refused or reset, or a request timed
    out, on every try (``retries`` further tries, each at the next base URL).

    Attributes
    ----------
    url : str
        The URL of the last try.
    cause : Exception
        httpx's error of the last try (also the exception's ``__cause__``).
    """

    def __init__(self, url: str, cause: Exception, tries: int) -> None:
        self.url = url
        self.cause = cause
        kind = type(cause).__name__
        super().__init__(f"no answer from {url} after {tries} tries: {kind}: {cause}")


def _loads(data: bytes) -> Any:
    # orjson: the service's parser, three times as fast on large answers.
    return json.loads(data) if _orjson is None else _orjson.loads(data)


def _default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serializable")


def _dumps(body: Any) -> bytes:
    if _orjson is None:
        return json.dumps(body, default=_default, separators=(",", ":")).encode()
    # orjson writes numpy arrays natively: a tenth of the time of tolist and json.
    text: bytes = _orjson.dumps(body, default=_default, option=_orjson.OPT_SERIALIZE_NUMPY)
    return text


def _methods(methods: Iterable[str] | str) -> list[str]:
    return [methods] if isinstance(methods, str) else list(methods)


def _aircraft(a: Aircraft | Mapping[str, Any]) -> dict[str, Any]:
    return a.to_dict() if isinstance(a, Aircraft) else dict(a)


def _given(**options: Any) -> dict[str, Any]:
    """The options that are not None, as request fields (a None one takes the default)."""
    out: dict[str, Any] = {}
    for key, value in options.items():
        if value is None:
            continue
        if isinstance(value, Mapping):
            value = dict(value)
        elif isinstance(value, Iterable) and not isinstance(value, str):
            value = list(value)
        out[key] = value
    return out


def _is_json(response: httpx.Response) -> bool:
    kind = str(response.headers.get("content-type", "")).split(";")[0].strip().lower()
    return kind == "application/json" or kind.endswith("+json")


def _problem_of(response: httpx.Response) -> ProblemError:
    try:
        body = _loads(response.content)
    except ValueError:
        body = None
    if not isinstance(body, dict) or "status" not in body:
        text = response.text[:200]
        body = {"status": response.status_code, "title": response.reason_phrase, "detail": text}
    return ProblemError(body)


def _relocated(problem: Mapping[str, Any], at: int, local: int, whole: int) -> dict[str, Any]:
    """A problem of one request's aircraft (or row) ``local`` as the whole batch's ``whole``:
    the index at position ``at`` of each error's ``loc``, and drcore's "at index" in the
    messages."""
    if local == whole:
        return dict(problem)
    said, says = f" at index {local} instead.", f" at index {whole} instead."
    errors = []
    for e in problem.get("errors") or []:
        e = dict(e)
        loc = list(e.get("loc") or [])
        if len(loc) > at and loc[at] == local:
            loc[at] = whole
            e["loc"] = loc
        if isinstance(e.get("msg"), str):
            e["msg"] = e["msg"].replace(said, says)
        errors.append(e)
    out = {**problem, "errors": errors}
    if isinstance(out.get("detail"), str):
        out["detail"] = out["detail"].replace(said, says)
    return out


def _of_row(problem: Mapping[str, Any], row: int) -> dict[str, Any]:
    """A one-row request's problem of a column (``loc`` ``["body", "columns", name]``) as the
    whole fleet's row ``row``'s: the row appended to the loc, "at index" to the messages."""
    says = f" at index {row} instead."
    errors = []
    for e in problem.get("errors") or []:
        e = dict(e)
        loc = list(e.get("loc") or [])
        if loc[:2] == ["body", "columns"] and len(loc) == 3:
            e["loc"] = [*loc, row]
        if isinstance(e.get("msg"), str) and e["msg"].endswith(" instead."):
            e["msg"] = e["msg"].removesuffix(" instead.") + says
        errors.append(e)
    out = {**problem, "errors": errors}
    if isinstance(out.get("detail"), str) and out["detail"].endswith(" instead."):
        out["detail"] = out["detail"].removesuffix(" instead.") + says
    return out


# --- columns: numpy in, JSON lists out; JSON columns in, numpy out ------------------------------


def _decode_column(value: Any) -> NDArray[Any]:
    """One JSON column as the library's array: ``{"re", "im"}`` complex, null masked (over
    zeros, as the library masks), booleans a bool array (False where null)."""
    if isinstance(value, dict):
        re_ = np.array(value["re"], dtype=np.float64)
        im = np.array(value["im"], dtype=np.float64)
        missing = np.isnan(re_) | np.isnan(im)
        data = re_ + 1j * im
        data[missing] = 0
        return np.ma.MaskedArray(data, mask=missing)
    first = next((v for v in value if v is not None), None)
    if isinstance(first, bool):
        # null only in the rows that could not be evaluated, which the library's boolean
        # columns give as False.
        return np.array([v is True for v in value], dtype=np.bool_)
    floats = np.array(value, dtype=np.float64)  # null -> NaN
    missing = np.isnan(floats)
    floats[missing] = 0
    return np.ma.MaskedArray(floats, mask=missing)


def _decode_columns(answer: Any) -> dict[str, dict[str, NDArray[Any]]]:
    """The answer's groups as the library's: the methods' (under ``columns``), then every
    other group beside it (the other modes', the ratios', ...) in the answer's order."""
    groups = dict(answer["columns"])
    groups |= {g: v for g, v in answer.items() if g not in ("columns", "row_errors")}
    return {
        group: {name: _decode_column(col) for name, col in fields.items()}
        for group, fields in groups.items()
    }


def _plain(column: Any, complex_parts: bool) -> Any:
    """A masked column as the library's ``masked=False`` one: NaN where masked (a complex one
    NaN in both parts, or with ``complex_parts`` its parts ``{"re", "im"}``)."""
    if not isinstance(column, np.ma.MaskedArray):
        return column
    data, mask = np.ma.getdata(column), np.ma.getmaskarray(column)
    if np.iscomplexobj(data):
        re, im = data.real.copy(), data.imag.copy()
        re[mask] = im[mask] = np.nan
        return {"re": re, "im": im} if complex_parts else re + 1j * im
    return np.where(mask, np.nan, data)


def _row_problem(error: Mapping[str, Any], row: int) -> ProblemError:
    """A row error of the columnar answer as the problem the library's InputError would be,
    at the whole batch's ``row`` (the request's own row last in its ``loc``)."""
    item = {"loc": error["loc"], "msg": error["msg"]}
    problem = {"type": "urn:drcore:problem:invalid-input", "title": "Invalid input",
               "status": 422, "detail": error["msg"], "errors": [item]}  # fmt: skip
    at = len(error["loc"]) - 1
    return ProblemError(_relocated(problem, at, int(error["row"]), row), row)


def _raise_row_error(answer: Mapping[str, Any], rows: Sequence[int] | NDArray[Any]) -> None:
    """Raise the first row error of a columnar answer (its rows ``rows`` of the whole batch),
    if it has one."""
    if answer.get("row_errors"):
        e = answer["row_errors"][0]
        raise _row_problem(e, int(rows[e["row"]]))


def _row_problems(
    answers: Sequence[Mapping[str, Any]], places: Sequence[Sequence[int] | NDArray[Any]]
) -> dict[int, ProblemError]:
    """Every row error of the answers, by its row of the whole batch (``places``: each
    answer's rows)."""
    return {
        int(at[e["row"]]): _row_problem(e, int(at[e["row"]]))
        for a, at in zip(answers, places, strict=True)
        for e in a.get("row_errors", ())
    }


def _length(fields: Mapping[str, NDArray[Any]]) -> int:
    return len(next(iter(fields.values()))) if fields else 0


def _field_order(orders: Iterable[Sequence[str]]) -> list[str]:
    """Every field of the parts once, in their order: a name one part lacks goes after the
    name it follows in a part that has it, and a run of warnings in the library's order of
    codes."""
    out: list[str] = []
    for order in orders:
        prev: str | None = None
        for name in order:
            if name not in out:
                out.insert(0 if prev is None else out.index(prev) + 1, name)
            prev = name
    rank = {f"warn_{c}": i for i, c in enumerate(WARNING_CODES)}
    for i, name in enumerate(out):  # each run of warnings, sorted in place
        if name in rank and (i == 0 or out[i - 1] not in rank):
            j = i
            while j < len(out) and out[j] in rank:
                j += 1
            out[i:j] = sorted(out[i:j], key=rank.__getitem__)
    return out


def _join(parts: Sequence[dict[str, dict[str, NDArray[Any]]]]) -> dict[str, dict[str, Any]]:
    """Consecutive parts' columns end to end. A warning column that one part lacks (the library
    answers ``warn_<code>`` only where some row has it) is False over that part."""
    if len(parts) == 1:
        return parts[0]
    out: dict[str, dict[str, Any]] = {}
    for method in parts[0]:
        names = _field_order(list(p[method]) for p in parts)
        fields: dict[str, Any] = {}
        for name in names:
            pieces = [
                p[method].get(name, np.zeros(_length(p[method]), dtype=np.bool_)) for p in parts
            ]
            data = np.concatenate([np.ma.getdata(x) for x in pieces])
            if any(isinstance(x, np.ma.MaskedArray) for x in pieces):
                mask = np.concatenate([np.ma.getmaskarray(x) for x in pieces])
                fields[name] = np.ma.MaskedArray(data, mask=mask)
            else:
                fields[name] = data
        out[method] = fields
    return out


def _scatter(
    groups: Sequence[tuple[NDArray[np.intp], dict[str, dict[str, Any]]]], n: int
) -> dict[str, dict[str, Any]]:
    """Row groups' columns (one group per units) put back at their rows."""
    out: dict[str, dict[str, Any]] = {}
    for method in groups[0][1]:
        names = _field_order(list(g[method]) for _, g in groups)
        fields: dict[str, Any] = {}
        for name in names:
            sample = next(g[method][name] for _, g in groups if name in g[method])
            data = np.zeros(n, dtype=np.ma.getdata(sample).dtype)
            mask = np.zeros(n, dtype=np.bool_)
            for rows, g in groups:
                if name in g[method]:
                    data[rows] = np.ma.getdata(g[method][name])
                    mask[rows] = np.ma.getmaskarray(g[method][name])
            masked = isinstance(sample, np.ma.MaskedArray)
            fields[name] = np.ma.MaskedArray(data, mask=mask) if masked else data
        out[method] = fields
    return out


def _array(value: ArrayLike) -> NDArray[Any]:
    """A column as an array; numbers as float64, which the JSON writer takes as it is."""
    array = np.asarray(value)
    if array.dtype.kind in "iuf":
        return array.astype(np.float64, copy=False)
    return array


def _column_arrays(columns: Mapping[str, ArrayLike | None]) -> tuple[dict[str, Any], int]:
    """Columns as arrays (scalars broadcast), left out where None, and their length."""
    arrays = {k: _array(v) for k, v in columns.items() if v is not None}
    lengths = {a.shape[0] for a in arrays.values() if a.ndim >= 1}
    if len(lengths) > 1:
        raise InputError("columns", "arrays of one length", f"lengths {sorted(lengths)}")
    n = lengths.pop() if lengths else 1
    return {k: a if a.ndim >= 1 else np.full(n, a.item()) for k, a in arrays.items()}, n


def _unit_groups(
    units: str | Sequence[str] | NDArray[Any], n: int
) -> list[tuple[str, NDArray[np.intp] | None]]:
    """The rows of each unit system: ``[(units, None)]`` (every row) for one system, else
    each system's row indices."""
    if isinstance(units, str):
        return [(units, None)]
    per_row = np.asarray(units).astype(str).ravel()
    if per_row.shape[0] != n:
        raise InputError("units", f"one per row ({n})", f"{per_row.shape[0]} units")
    return [(str(u), np.flatnonzero(per_row == u)) for u in np.unique(per_row)]


def _per_row(name: str, value: Any, n: int) -> NDArray[np.float64] | float | None:
    """A gain or washout: one number (sent as it is), or a column of ``n`` (as floats)."""
    if value is None:
        return None
    try:
        x = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(name, "a number or a column of numbers", repr(value)[:60]) from None
    if x.ndim == 0:
        return float(x)
    if x.ndim > 1 or x.shape[0] not in (1, n):
        raise InputError(name, f"one number or a column of {n} (like the other columns)",
                         f"shape {x.shape}")  # fmt: skip
    return np.broadcast_to(x, (n,))


def _sent(x: NDArray[np.float64] | float, rows: NDArray[np.intp]) -> Any:
    """A request's part of a gain or washout column (NaN, no washout, as null)."""
    if isinstance(x, float):
        return x
    return [None if v != v else v for v in x[rows].tolist()]


def _complex_rows(value: Mapping[str, Any]) -> NDArray[np.complex128]:
    """Rows of complex numbers from their parts (NaN where null)."""
    re, im = np.array(value["re"], dtype=np.float64), np.array(value["im"], dtype=np.float64)
    out = np.empty(re.shape, dtype=np.complex128)
    out.real, out.imag = re, im
    return out


def _decode_fleet(name: str, value: Any) -> Any:
    """A column of the yaw damper's answer as the library's: complex128 from its parts,
    float64 from numbers, flags and Levels (NaN where null); the reasons a list."""
    if name == "reason":
        return list(value)
    if isinstance(value, dict):
        out = np.empty(len(value["re"]), dtype=np.complex128)
        out.real = np.array(value["re"], dtype=np.float64)
        out.imag = np.array(value["im"], dtype=np.float64)
        return out
    return np.array(value, dtype=np.float64)


def _per_design(key: str, value: Any) -> Any:
    """A fleet's uncertainty answer as the library's: each figure's list of one entry per
    design a numpy array (NaN where null; the counts, ``samples``, int64; the intervals'
    pairs (designs, 2)); the names, the set names and None as they are."""
    if isinstance(value, Mapping):
        return {k: _per_design(k, v) for k, v in value.items()}
    if not isinstance(value, list) or any(isinstance(v, str) for v in value):
        return value
    if key in ("samples", "invalid_samples"):
        return np.array(value, dtype=np.int64)
    if value and isinstance(value[0], list):
        return np.array([[np.nan if x is None else x for x in v] for v in value], np.float64)
    return np.array([np.nan if x is None else x for x in value], dtype=np.float64)


def _scatter_designs(parts: list[Any], places: list[NDArray[np.intp]], n: int) -> Any:
    """The requests' per-design figures (``parts``, of the rows ``places``) as one answer's,
    in the fleet's row order."""
    first = parts[0]
    if isinstance(first, dict):
        return {k: _scatter_designs([p[k] for p in parts], places, n) for k in first}
    if isinstance(first, np.ndarray):
        out = np.empty((n, *first.shape[1:]), dtype=first.dtype)
        for part, at in zip(parts, places, strict=True):
            out[at] = part
        return out
    if isinstance(first, list):  # the requirement sets' names
        names: list[Any] = [None] * n
        for part, at in zip(parts, places, strict=True):
            for j, r in enumerate(at.tolist()):
                names[r] = part[j]
        return names
    return first  # the same in every request: a distribution's name, a None


_FLEET_WIDE = ("samples", "seed", "correlation", "interval", "quantiles")
"""The keys of a fleet's uncertainty answer that are not per design."""


def _join_uncertainty(
    answers: list[Any], places: list[NDArray[np.intp]], n: int, samples: int
) -> dict[str, Any]:
    """The answers of a fleet's uncertainty requests as :func:`drcore.uncertainty`'s with
    ``units``: the same keys in order, each per-design figure an array over the whole fleet."""
    out: dict[str, Any] = {}
    for key, value in answers[0].items():
        if key in _FLEET_WIDE:
            out[key] = value
        elif key == "warnings":
            out[key] = []
        else:
            parts = [_per_design(key, a[key]) for a in answers]
            out[key] = _scatter_designs(parts, places, n)
    out["warnings"] = invalid_samples_warnings(out["invalid_samples"], samples, False)
    return out


# --- plans: what a call sends, and how its answers become the library's result ------------------


@dataclass(frozen=True, slots=True)
class _Plan(Generic[T]):
    """The requests of one call (path, JSON body or None for a GET), and the result of their
    answers in order."""

    requests: list[tuple[str, bytes | None]]
    finish: Callable[[list[Any]], T]
    check: Callable[[int, Any], None] | None = None
    """Called with each answer (and its request's position) as it arrives: raises to fail
    the call at once, the other requests cancelled."""
    sizes: list[int] = field(default_factory=list)
    """The aircraft of each request, for a progress bar (one each when empty)."""
    accept: str = "application/json"
    relocate: Callable[[int, ProblemError], ProblemError] | None = None
    """A request's problem (and its position) as the whole call's: a bad row of a split
    fleet named at its place in the whole fleet."""


def _located(plan: _Plan[Any], i: int, exc: ProblemError) -> ProblemError:
    return exc if plan.relocate is None else plan.relocate(i, exc)


def _checked(plan: _Plan[Any], i: int, answer: Any) -> Any:
    if plan.check is not None:
        plan.check(i, answer)
    return answer


def _blocks_of(items: list[Any], block: int) -> Iterator[list[Any]]:
    for a in range(0, len(items), block):
        yield items[a : a + block]


class _Progress:
    """A tqdm bar over a call's aircraft (or requests), updated as each request is answered,
    from any thread."""

    def __init__(self, plan: _Plan[Any]) -> None:
        self.sizes = plan.sizes or [1] * len(plan.requests)
        self.bar = _progress.bar(sum(self.sizes), "aircraft" if plan.sizes else "request")
        self.lock = threading.Lock()

    def done(self, i: int) -> None:
        with self.lock:
            self.bar.update(self.sizes[i])

    def close(self) -> None:
        self.bar.close()


class _Base:
    """What the two clients share: settings, the plans of each call, retries' delays, the
    replicas' cool-downs."""

    def __init__(
        self,
        base_url: str | Sequence[str] = "http://127.0.0.1:8000",
        *,
        api_key: str | None = None,
        timeout: float | httpx.Timeout = 60.0,
        retries: int = 3,
        backoff: float = 0.25,
        max_backoff: float = 8.0,
        max_batch_items: int = DEFAULT_MAX_BATCH_ITEMS,
        concurrency: int = 4,
        cooldown: float = DEFAULT_COOLDOWN_S,
        headers: Mapping[str, str] | None = None,
    ) -> None:
        urls = [base_url] if isinstance(base_url, str) else list(base_url)
        if not urls:
            raise InputError("base_url", "at least one URL", "an empty list")
        for url in urls:
            if not isinstance(url, str) or not url.startswith(("http://", "https://")):
                raise InputError("base_url", "http:// or https:// URLs", repr(url)[:60])
        self.base_urls = [u.rstrip("/") for u in urls]
        self.retries = int(retries)
        self.backoff = float(backoff)
        self.max_backoff = float(max_backoff)
        self.max_batch_items = int(max_batch_items)
        self.max_samples = DEFAULT_MAX_SAMPLES
        """Designs times samples per uncertainty request: lowered by a 413 naming the
        server's smaller ``DRCORE_MAX_SAMPLES``."""
        self.concurrency = max(1, int(concurrency))
        self.cooldown = float(cooldown)
        self._timeout = timeout
        self._headers = {"Content-Type": "application/json", "Accept": "application/json"}
        if api_key is not None:
            self._headers["Authorization"] = f"Bearer {api_key}"
        self._headers.update(headers or {})
        self._next = 0
        self._down: dict[int, float] = {}
        """Base URLs (by position) that refused a connection, and until when they are passed
        over (time.monotonic)."""

    def _pick(self, attempt: int, slot: int) -> int:
        """The base URL of a request's try: the next in turn from ``slot``, passing over the
        ones cooling down after a refused connection (the one back soonest if all are)."""
        n = len(self.base_urls)
        order = [(slot + attempt + k) % n for k in range(n)]
        if not self._down:
            return order[0]
        now = _clock()
        for i in order:
            if self._down.get(i, 0.0) <= now:
                return i
        return min(order, key=lambda i: self._down.get(i, 0.0))

    def _failed(self, i: int, exc: Exception) -> None:
        if isinstance(exc, _REFUSED) and self.cooldown > 0:
            self._down[i] = _clock() + self.cooldown

    def _answered(self, i: int) -> None:
        if self._down:
            self._down.pop(i, None)

    def _slot(self) -> int:
        """Where a call's first request goes: the base URLs in turn, call after call."""
        slot = self._next
        self._next = (self._next + 1) % len(self.base_urls)
        return slot

    def _delay(self, attempt: int, response: httpx.Response | None) -> float:
        after = response.headers.get("retry-after") if response is not None else None
        if after is not None and after.isdigit():
            return min(float(after), self.max_backoff)
        return float(min(self.backoff * 2**attempt, self.max_backoff))

    def _answer(self, response: httpx.Response) -> Any:
        """The answer: parsed JSON, or the text of any other content (an SVG picture)."""
        if not response.is_success:
            raise _problem_of(response)
        return _loads(response.content) if _is_json(response) else response.text

    def _shrink(self, exc: ProblemError) -> bool:
        """Lower the item limit to a 413's (``at most N aircraft``), or the samples' (``at
        most N samples in all``); whether it did."""
        samples = _SAMPLES_LIMIT.search(exc.detail) if exc.status == 413 else None
        if samples is not None and 0 < int(samples.group(1)) < self.max_samples:
            self.max_samples = int(samples.group(1))
            return True
        found = _LIMIT.search(exc.detail) if exc.status == 413 else None
        if found is None or not 0 < int(found.group(1)) < self.max_batch_items:
            return False
        self.max_batch_items = int(found.group(1))
        return True

    # The plans: one per entry point of the library. A new one is one more, and its twin on
    # each client a line.

    def _plan_single(self, path: str, body: dict[str, Any], accept: str = "") -> _Plan[Any]:
        finish: Callable[[list[Any]], Any] = lambda answers: answers[0]  # noqa: E731
        return _Plan([(path, _dumps(body))], finish, accept=accept or "application/json")

    def _plan_evaluate(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        methods: Iterable[str] | str,
        handling_qualities: Mapping[str, Any] | None,
    ) -> _Plan[Any]:
        body = {**_aircraft(aircraft), "methods": _methods(methods)}
        if handling_qualities is not None:  # an aircraft's own wins, as in the library
            body.setdefault("handling_qualities", dict(handling_qualities))
        return self._plan_single(_PREFIX, body)

    def _plan_yaw_damper(
        self, aircraft: Aircraft | Mapping[str, Any], gain: float | None,
        target: Mapping[str, Any] | None, washout_s: float | None,
        gain_range: Sequence[float] | None, model: str,
        handling_qualities: Mapping[str, Any] | None, locus_points: int,
    ) -> _Plan[Any]:  # fmt: skip
        given = {"gain": gain, "target": target, "washout_s": washout_s,
                 "gain_range": None if gain_range is None else list(gain_range)}  # fmt: skip
        body = {**_aircraft(aircraft), **{k: v for k, v in given.items() if v is not None}}
        body |= {"model": model, "locus_points": locus_points}
        if handling_qualities is not None:  # an aircraft's own wins, as in the library
            body.setdefault("handling_qualities", dict(handling_qualities))
        return self._plan_single(f"{_PREFIX}/yaw-damper", body)

    def _plan_uncertainty(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        handling_qualities: Mapping[str, Any] | None,
        uncertain: Mapping[str, Mapping[str, float]],
        samples: int,
        seed: int | None,
        correlation: Sequence[Sequence[float]] | Mapping[str, float] | None,
        methods: Iterable[str] | str,
        modes: Iterable[str] | str | None,
        units: str | Sequence[str] | NDArray[Any] | None,
    ) -> _Plan[Any]:
        if units is not None:
            return self._plan_uncertainty_columns(aircraft, handling_qualities, uncertain,
                                                  samples, seed, correlation, methods, modes,
                                                  units)  # fmt: skip
        body = {**_aircraft(aircraft), "uncertain": dict(uncertain), "samples": samples,
                "methods": _methods(methods)}  # fmt: skip
        if handling_qualities is not None:
            body["handling_qualities"] = dict(handling_qualities)
        for key, value in (("seed", seed), ("correlation", correlation), ("modes", modes)):
            if value is not None:
                body[key] = [value] if key == "modes" and isinstance(value, str) else value
        return self._plan_single(_UNCERTAINTY, body)

    def _plan_uncertainty_columns(
        self,
        aircraft: Any,
        handling_qualities: Mapping[str, Any] | None,
        uncertain: Mapping[str, Mapping[str, float]],
        samples: int,
        seed: int | None,
        correlation: Sequence[Sequence[float]] | Mapping[str, float] | None,
        methods: Iterable[str] | str,
        modes: Iterable[str] | str | None,
        units: str | Sequence[str] | NDArray[Any],
    ) -> _Plan[dict[str, Any]]:
        if not isinstance(aircraft, Mapping):
            raise InputError("aircraft", "columns (a mapping) with units", type(aircraft).__name__)
        arrays, n = _column_arrays(aircraft)
        groups = [(u, np.arange(n) if rows is None else rows) for u, rows in _unit_groups(units, n)]
        if seed is None:  # one for every request: the designs share their normal scores
            seed = int(np.random.default_rng().integers(2**53))
        options = {"uncertain": dict(uncertain), "samples": samples, "seed": seed,
                   "methods": _methods(methods)}  # fmt: skip
        options |= _given(handling_qualities=handling_qualities, correlation=correlation,
                          modes=[modes] if isinstance(modes, str) else modes)  # fmt: skip
        # Designs per request: the item limit, and the samples' (designs times samples).
        per = samples if isinstance(samples, int) and samples > 0 else 1
        step = max(1, min(self.max_batch_items, self.max_samples // per))
        requests: list[tuple[str, bytes | None]] = []
        places: list[NDArray[np.intp]] = []
        for unit, rows in groups:
            for start in range(0, max(len(rows), 1), step):
                part = rows[start : start + step]
                places.append(part)
                body = {"columns": {c: a[part] for c, a in arrays.items()}, "units": unit,
                        **options}  # fmt: skip
                requests.append((_UNCERTAINTY_COLUMNS, _dumps(body)))

        def relocate(i: int, exc: ProblemError) -> ProblemError:
            """A bad design of request ``i`` named at its row of the whole fleet."""
            at = places[i]
            found = _AT_INDEX.search(exc.detail)
            if exc.status != 422 or n == 1:
                return exc
            if found is None and len(at) == 1:
                # A request of one design: drcore names no row, the design is the request's.
                return ProblemError(_of_row(exc.problem, int(at[0])), int(at[0]))
            if found is None or not int(found.group(1)) < len(at):
                return exc
            local = int(found.group(1))
            whole = int(at[local])
            errors = exc.problem.get("errors") or [{}]
            pos = len(errors[0].get("loc") or [0]) - 1
            return ProblemError(_relocated(exc.problem, pos, local, whole), whole)

        def finish(answers: list[Any]) -> dict[str, Any]:
            return _join_uncertainty(answers, places, n, samples)

        return _Plan(requests, finish, sizes=[len(p) for p in places], relocate=relocate)

    def _plan_sweep(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str,
        handling_qualities: Mapping[str, Any] | None,
        fields: Iterable[str] | None,
        svg: bool = False,
    ) -> _Plan[Any]:
        try:
            points = np.asarray(values, dtype=np.float64).ravel()
        except (TypeError, ValueError) as exc:
            raise InputError("values", "a list of finite numbers", repr(values)[:60]) from exc
        body = {
            "aircraft": _aircraft(aircraft),
            "parameter": parameter,
            "values": points,
            "methods": _methods(methods),
            **_given(handling_qualities=handling_qualities, fields=fields),
        }
        if svg:
            return self._plan_single(f"{_PREFIX}/sweep/svg", body, _SVG)
        return self._plan_single(f"{_PREFIX}/sweep", body)

    def _plan_sensitivity(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameters: Iterable[str] | None,
        methods: Iterable[str] | str,
        units: str | Sequence[str] | NDArray[Any] | None,
    ) -> _Plan[dict[str, Any]]:
        if units is None:
            body = {**_aircraft(aircraft), "methods": _methods(methods)}
            if parameters is not None:
                body["parameters"] = _methods(parameters)
            return self._plan_single(f"{_PREFIX}/sensitivity", body)
        # Columns: the columnar batch's jacobian columns, as the library's arrays (NaN where
        # a root has no derivative); the fewest other columns beside them.
        if not isinstance(aircraft, Mapping):
            raise InputError("aircraft", "columns (a mapping) with units", type(aircraft).__name__)
        chosen, params = _check_sensitive(methods), _check_parameters(parameters)
        options = {"jacobian": list(params), "fields": ["damping_rate_per_s"]}
        plan = self._plan_columns(aircraft, units, chosen, options)

        def finish(answers: list[Any]) -> dict[str, Any]:
            cols = plan.finish(answers)
            return {
                m: {q: {p: _plain(cols[m][jacobian_columns(q, p)], False) for p in params}
                    for q in SENSITIVITY_QUANTITIES}
                for m in chosen
            }  # fmt: skip

        return _Plan(plan.requests, finish, plan.check, plan.sizes)

    def _plan_mode_shape(
        self, aircraft: Aircraft | Mapping[str, Any], method: str, svg: bool = False
    ) -> _Plan[Any]:
        body = {**_aircraft(aircraft), "method": method}
        if svg:
            return self._plan_single(f"{_PREFIX}/mode-shape/svg", body, _SVG)
        return self._plan_single(f"{_PREFIX}/mode-shape", body)

    def _plan_response(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        initial: Mapping[str, float] | None,
        duration_s: float,
        num: int,
        model: str,
        input: Mapping[str, Any] | None = None,
        svg: bool = False,
    ) -> _Plan[Any]:
        body = {**_aircraft(aircraft), "duration_s": duration_s, "num": num, "model": model}
        body |= _given(initial=initial, input=input)
        if svg:
            return self._plan_single(f"{_PREFIX}/response/svg", body, _SVG)
        return self._plan_single(f"{_PREFIX}/response", body)

    def _plan_examples(self) -> _Plan[dict[str, Any]]:
        def finish(answers: list[Any]) -> dict[str, Any]:
            return {e["id"]: e["request"] for e in answers[0]["examples"]}

        return _Plan([(_EXAMPLES, None)], finish)

    def _plan_requirements(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        handling_qualities: Mapping[str, Any] | None,
        parameters: Iterable[str] | None,
        methods: Iterable[str] | str,
    ) -> _Plan[Any]:
        body = _aircraft(aircraft)
        if handling_qualities is not None:
            body["handling_qualities"] = dict(handling_qualities)
        if parameters is not None:
            body["parameters"] = [parameters] if isinstance(parameters, str) else list(parameters)
        body["methods"] = _methods(methods)
        return self._plan_single("/v1/dutch-roll/requirements", body)

    def _plan_transfer_functions(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        outputs: Iterable[str] | None,
        inputs: Iterable[str] | None,
        model: str,
        frequencies_rad_s: Iterable[float] | None,
        svg: bool = False,
    ) -> _Plan[Any]:
        body = {**_aircraft(aircraft), "model": model}
        body |= _given(outputs=outputs, inputs=inputs, frequencies_rad_s=frequencies_rad_s)
        if svg:
            return self._plan_single(f"{_PREFIX}/transfer-functions/svg", body, _SVG)
        return self._plan_single(f"{_PREFIX}/transfer-functions", body)

    def _plan_batch(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str,
        errors: str,
        handling_qualities: Mapping[str, Any] | None,
        fields: Iterable[str] | None,
    ) -> _Plan[list[Any]]:
        if errors not in ("raise", "collect"):
            raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
        if isinstance(aircraft, Aircraft | Mapping | str | bytes):
            raise InputError("aircraft", "a list of aircraft", type(aircraft).__name__)
        rows = [_aircraft(a) for a in aircraft]
        options = {"methods": _methods(methods)}
        options |= _given(handling_qualities=handling_qualities, fields=fields)
        step = self.max_batch_items
        starts = range(0, max(len(rows), 1), step)
        requests: list[tuple[str, bytes | None]] = [
            (_BATCH, _dumps({"aircraft": rows[i : i + step], **options})) for i in starts
        ]
        sizes = [len(rows[i : i + step]) for i in starts]

        def finish(answers: list[Any]) -> list[Any]:
            out: list[Any] = []
            for answer in answers:
                for local, item in enumerate(answer["results"]):
                    if isinstance(item, dict) and item.keys() == {"error"}:
                        # ["body", "aircraft", i, ...]: i the whole batch's
                        problem = _relocated(item["error"], 2, local, len(out))
                        out.append(ProblemError(problem, len(out)))
                    else:
                        out.append(item)
            if errors == "raise":
                first = next((x for x in out if isinstance(x, ProblemError)), None)
                if first is not None:
                    raise first
            return out

        return _Plan(requests, finish, sizes=sizes)

    def _plan_batch_blocks(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str,
        errors: str,
        handling_qualities: Mapping[str, Any] | None,
        fields: Iterable[str] | None,
        block: int,
    ) -> _Plan[Iterator[list[Any]]]:
        if isinstance(block, bool) or not (isinstance(block, int) and block >= 1):
            raise InputError("block", "an integer >= 1", repr(block)[:60])
        plan = self._plan_batch(aircraft, methods, errors, handling_qualities, fields)

        def finish(answers: list[Any]) -> Iterator[list[Any]]:
            return _blocks_of(plan.finish(answers), block)

        return _Plan(plan.requests, finish, plan.check, plan.sizes)

    def _plan_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any],
        methods: Iterable[str] | str,
        options: Mapping[str, Any],
    ) -> _Plan[dict[str, Any]]:
        arrays, n = _column_arrays(columns)
        groups = _unit_groups(units, n)
        chosen = _methods(methods)
        options = dict(options)
        errors = options.pop("errors", "raise")
        if errors not in ("raise", "collect"):
            raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
        collect = errors == "collect"
        masked = options.pop("masked", True)
        complex_parts = options.pop("complex_parts", False)
        options.pop("nulls", None)  # the contract's columns hold numbers: a None is a 422
        sent = _given(**options)
        step = self.max_batch_items
        requests: list[tuple[str, bytes | None]] = []
        spans: list[int] = []  # the number of requests of each group
        places: list[NDArray[np.intp]] = []  # the rows of each request
        for unit, rows in groups:
            m = n if rows is None else len(rows)
            starts = range(0, max(m, 1), step)
            for start in starts:
                part = slice(start, start + step)
                everywhere = np.arange(start, min(start + step, max(m, 1)))
                places.append(everywhere if rows is None else rows[part])
                body_columns = {
                    k: (a[part] if rows is None else a[rows[part]]) for k, a in arrays.items()
                }
                body = {"columns": body_columns, "units": unit, "methods": chosen, **sent}
                requests.append((_BATCH, _dumps(body)))
            spans.append(len(starts))

        def check(i: int, answer: Any) -> None:
            if not collect:
                _raise_row_error(answer, places[i])

        def finish(answers: list[Any]) -> dict[str, Any]:
            problems = _row_problems(answers, places)
            if problems and not collect:
                raise problems[min(problems)]
            parts = [_decode_columns(a) for a in answers]
            joined, at = [], 0
            for count in spans:
                joined.append(_join(parts[at : at + count]))
                at += count
            if groups[0][1] is None:
                result: dict[str, Any] = joined[0]
            else:
                located = [(rows, j) for (_, rows), j in zip(groups, joined, strict=True)]
                result = _scatter([(r, j) for r, j in located if r is not None], n)
            if not masked:
                result = {
                    g: {k: _plain(c, complex_parts) for k, c in cols.items()}
                    for g, cols in result.items()
                }
            if collect:
                result["errors"] = dict(sorted(problems.items()))
            return result

        return _Plan(requests, finish, check, [len(p) for p in places])

    def _plan_yaw_damper_columns(
        self, columns: Mapping[str, ArrayLike | None], units: str | Sequence[str] | NDArray[Any],
        gain: Any, target: Mapping[str, Any] | None, washout_s: Any,
        gain_range: Sequence[float] | None, model: str,
        handling_qualities: Mapping[str, Any] | None, locus_points: int, errors: str,
    ) -> _Plan[dict[str, Any]]:  # fmt: skip
        if errors not in ("raise", "collect"):
            raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
        collect = errors == "collect"
        arrays, n = _column_arrays(columns)
        groups = [(u, np.arange(n) if rows is None else rows) for u, rows in _unit_groups(units, n)]
        k, tau = _per_row("gain", gain, n), _per_row("washout_s", washout_s, n)
        if isinstance(k, np.ndarray) and gain_range is None and n:
            # The library widens the default range to the fleet's largest gain: every
            # request is sent that one range (a gain it cannot take is the server's to name).
            top = float(k.max())
            if np.isfinite(k).all() and float(k.min()) >= 0.0 and top <= GAIN_MAX:
                gain_range = [DEFAULT_GAIN_RANGE[0], max(DEFAULT_GAIN_RANGE[1], top)]
        options = _given(target=target, gain_range=gain_range,
                         handling_qualities=handling_qualities)  # fmt: skip
        options |= {"model": model, "locus_points": locus_points}
        step = self.max_batch_items
        requests: list[tuple[str, bytes | None]] = []
        places: list[NDArray[np.intp]] = []  # the rows of each request
        for unit, rows in groups:
            for start in range(0, max(len(rows), 1), step):
                part = rows[start : start + step]
                places.append(part)
                body: dict[str, Any] = {
                    "columns": {c: a[part] for c, a in arrays.items()},
                    "units": unit,
                    **options,
                }
                if k is not None:
                    body["gain"] = _sent(k, part)
                if tau is not None:
                    body["washout_s"] = _sent(tau, part)
                requests.append((_YAW_DAMPER_COLUMNS, _dumps(body)))

        def check(i: int, answer: Any) -> None:
            if not collect:
                _raise_row_error(answer, places[i])

        def finish(answers: list[Any]) -> dict[str, Any]:
            problems = _row_problems(answers, places)
            if problems and not collect:
                raise problems[min(problems)]
            out: dict[str, Any] = {}
            for a, at in zip(answers, places, strict=True):
                for name, value in a["columns"].items():
                    col = _decode_fleet(name, value)
                    if name not in out:  # the first request's shows the column's kind
                        out[name] = (
                            [None] * n if isinstance(col, list)
                            else np.full(n, np.nan, dtype=col.dtype)
                        )  # fmt: skip
                    if isinstance(col, list):
                        for j, r in enumerate(at.tolist()):
                            out[name][r] = col[j]
                    else:
                        out[name][at] = col
            if collect:
                out["errors"] = dict(sorted(problems.items()))
            return out

        return _Plan(requests, finish, check, [len(p) for p in places])

    def _plan_transfer_functions_columns(
        self, columns: Mapping[str, ArrayLike | None], units: str | Sequence[str] | NDArray[Any],
        outputs: Iterable[str] | None, inputs: Iterable[str] | None, model: str, errors: str,
    ) -> _Plan[dict[str, Any]]:  # fmt: skip
        if errors not in ("raise", "collect"):
            raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
        collect = errors == "collect"
        arrays, n = _column_arrays(columns)
        groups = [(u, np.arange(n) if rows is None else rows) for u, rows in _unit_groups(units, n)]
        has = {
            c: np.array([any(k in arrays and arrays[k][i] is not None for k in names)
                         for i in range(n)], dtype=bool)
            for c, names in _CONTROL_COLUMNS.items()
        }  # fmt: skip
        outs = None if outputs is None else list(outputs)
        asked = None if inputs is None else list(inputs)
        # The controls the whole fleet is answered for, when they are sure; otherwise each
        # request is sent as asked, for the server to refuse as the library would.
        fleet = [c for c in _CONTROL_COLUMNS if has[c].any()] if asked is None else asked
        known = bool(fleet) and all(c in has and has[c].any() for c in fleet)
        options = _given(outputs=outs, model=model)
        step = self.max_batch_items
        requests: list[tuple[str, bytes | None]] = []
        places: list[NDArray[np.intp]] = []  # the rows of each request
        for unit, rows in groups:
            for start in range(0, max(len(rows), 1), step):
                part = rows[start : start + step]
                sent = asked
                if known:
                    # A request whose rows lack a control the fleet has leaves it out (its
                    # rows are NaN in it, as the library's), or asks for the other control
                    # only for the rows' denominators and errors.
                    sent = [c for c in fleet if has[c][part].any()]
                    sent = sent or [c for c in _CONTROL_COLUMNS if has[c][part].any()]
                    if not sent:  # no control in these rows: nothing the server can answer
                        continue
                places.append(part)
                body: dict[str, Any] = {
                    "columns": {c: a[part] for c, a in arrays.items()},
                    "units": unit,
                    **options,
                    **({} if sent is None else {"inputs": sent}),
                }
                requests.append((_TRANSFER_COLUMNS, _dumps(body)))

        def check(i: int, answer: Any) -> None:
            if not collect:
                _raise_row_error(answer, places[i])

        def finish(answers: list[Any]) -> dict[str, Any]:
            problems = _row_problems(answers, places)
            if problems and not collect:
                raise problems[min(problems)]
            pairs = [(o, c) for o in (outs or ("beta", "p", "r", "phi")) for c in fleet]
            den = np.full((n, 5), np.nan)
            poles = np.full((n, 4), complex(np.nan, np.nan))
            num = {p: np.full((n, 4), np.nan) for p in pairs}
            zeros = {p: np.full((n, 3), complex(np.nan, np.nan)) for p in pairs}
            gain = {p: np.full(n, np.nan) for p in pairs}
            for a, at in zip(answers, places, strict=True):
                for f in a["functions"]:
                    den[at] = np.array(f["denominator"], dtype=np.float64)
                    poles[at] = _complex_rows(f["poles"])
                    pair = (f["output"], f["input"])
                    if pair in num:
                        num[pair][at] = np.array(f["numerator"], dtype=np.float64)
                        zeros[pair][at] = _complex_rows(f["zeros"])
                        gain[pair][at] = np.array(f["gain"], dtype=np.float64)
            functions = [
                {"output": p[0], "input": p[1], "numerator": num[p], "denominator": den,
                 "poles": poles, "zeros": zeros[p], "gain": gain[p]}
                for p in pairs
            ]  # fmt: skip
            out: dict[str, Any] = {"model": model, "functions": functions}
            if collect:
                out["errors"] = dict(sorted(problems.items()))
            return out

        return _Plan(requests, finish, check, [len(p) for p in places])


class Client(_Base):
    """drcore over HTTP, synchronously: the library's entry points, same arguments, same answers.

    Parameters
    ----------
    base_url : str or sequence of str
        The service (``"http://127.0.0.1:8000"``), or several replicas: a batch's requests are
        spread over them in turn, and a retry goes to the next.
    api_key : str, optional
        Sent as ``Authorization: Bearer <key>``.
    timeout : float or httpx.Timeout
        Seconds for connecting, reading and writing each request.
    retries : int
        Further tries of a request after a connection error, a timeout or a 503 (or a proxy's
        502 or 504); then :class:`TransportError` (or the last 5xx's :class:`ProblemError`).
    backoff, max_backoff : float
        The delay before retry k is ``backoff * 2**k`` seconds, at most ``max_backoff`` (or the
        503's ``Retry-After``, at most ``max_backoff``).
    max_batch_items : int
        The server's limit of aircraft per batch: longer batches are split into requests of at
        most this many (a 413 naming a smaller limit lowers it).
    concurrency : int
        Requests of one call in flight at once (threads).
    cooldown : float
        Seconds a base URL that refused a connection is passed over, while another is not
        (0: tried in its turn again at once).
    headers : mapping, optional
        Further headers of every request.
    transport : httpx.BaseTransport, optional
        For tests, or a proxy or mounted transport.

    Examples
    --------
    >>> from drcore.client import Client
    >>> with Client("http://127.0.0.1:8000") as remote:  # doctest: +SKIP
    ...     remote.evaluate(drcore.examples()["jet-transport"])["methods"]["exact"]
    """

    def __init__(
        self,
        base_url: str | Sequence[str] = "http://127.0.0.1:8000",
        *,
        api_key: str | None = None,
        timeout: float | httpx.Timeout = 60.0,
        retries: int = 3,
        backoff: float = 0.25,
        max_backoff: float = 8.0,
        max_batch_items: int = DEFAULT_MAX_BATCH_ITEMS,
        concurrency: int = 4,
        cooldown: float = DEFAULT_COOLDOWN_S,
        headers: Mapping[str, str] | None = None,
        transport: httpx.BaseTransport | None = None,
    ) -> None:
        super().__init__(
            base_url,
            api_key=api_key,
            timeout=timeout,
            retries=retries,
            backoff=backoff,
            max_backoff=max_backoff,
            max_batch_items=max_batch_items,
            concurrency=concurrency,
            cooldown=cooldown,
            headers=headers,
        )
        self._http = httpx.Client(transport=transport, timeout=self._timeout)

    def close(self) -> None:
        """Close the connections."""
        self._http.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _send(self, path: str, body: bytes | None, slot: int, accept: str) -> Any:
        headers = self._headers | {"Accept": accept}
        attempt = 0
        while True:
            i = self._pick(attempt, slot)
            url = self.base_urls[i] + path
            response = None
            try:
                if body is None:
                    response = self._http.get(url, headers=headers)
                else:
                    response = self._http.post(url, content=body, headers=headers)
            except httpx.HTTPError as exc:
                self._failed(i, exc)
                if not isinstance(exc, _RETRIED) or attempt >= self.retries:
                    raise TransportError(url, exc, attempt + 1) from exc
            else:
                self._answered(i)
                if response.status_code not in _RETRIED_STATUS or attempt >= self.retries:
                    return self._answer(response)
            time.sleep(self._delay(attempt, response))
            attempt += 1

    def _run(self, make: Callable[[], _Plan[T]], progress: bool = False) -> T:
        while True:
            plan = make()
            bar = _Progress(plan) if progress else None
            first = self._slot()

            def one(
                i: int, plan: _Plan[T] = plan, bar: _Progress | None = bar, first: int = first
            ) -> Any:
                path, body = plan.requests[i]
                try:
                    sent = self._send(path, body, first + i, plan.accept)
                except ProblemError as exc:
                    located = _located(plan, i, exc)
                    if located is exc:
                        raise
                    raise located from exc
                answer = _checked(plan, i, sent)
                if bar is not None:
                    bar.done(i)
                return answer

            try:
                if len(plan.requests) == 1:
                    answers = [one(0)]
                else:
                    workers = min(self.concurrency, len(plan.requests))
                    with ThreadPoolExecutor(workers, thread_name_prefix="drcore-client") as pool:
                        answers = list(pool.map(one, range(len(plan.requests))))
            except ProblemError as exc:
                if self._shrink(exc):
                    continue
                raise
            finally:
                if bar is not None:
                    bar.close()
            return plan.finish(answers)

    def request(self, path: str, body: Mapping[str, Any]) -> Any:
        """POST ``body`` as JSON to ``path`` (``"/v1/dutch-roll/sensitivity"``) with the
        client's retries: the parsed JSON answer (the text of any other, an SVG picture), or
        :class:`ProblemError`. For endpoints this client does not wrap yet."""
        return self._run(lambda: self._plan_single(path, dict(body)))

    def evaluate(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        handling_qualities: Mapping[str, Any] | None = None,
    ) -> dict[str, Any]:
        """:func:`drcore.evaluate` over HTTP: one aircraft's report."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_evaluate(aircraft, methods, handling_qualities)

        result: dict[str, Any] = self._run(plan)
        return result

    def evaluate_batch(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        errors: str = "raise",
        handling_qualities: Mapping[str, Any] | None = None,
        fields: Iterable[str] | None = None,
        progress: bool = False,
    ) -> list[Any]:
        """:func:`drcore.evaluate_batch` over HTTP: reports in order; with
        ``errors="collect"`` a :class:`ProblemError` in place of each invalid aircraft (its
        ``index`` and ``errors[].loc`` the whole batch's). ``progress``: a tqdm bar."""

        def plan() -> _Plan[list[Any]]:
            return self._plan_batch(aircraft, methods, errors, handling_qualities, fields)

        result: list[Any] = self._run(plan, progress)
        return result

    def evaluate_batch_blocks(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        errors: str = "raise",
        handling_qualities: Mapping[str, Any] | None = None,
        fields: Iterable[str] | None = None,
        block: int = 1000,
        encodable: bool = False,
        progress: bool = False,
    ) -> Iterator[list[Any]]:
        """:func:`drcore.evaluate_batch_blocks` over HTTP: :meth:`evaluate_batch`'s answer
        ``block`` aircraft at a time. The reports are dicts, which
        :func:`drcore.report.encoded.encode` writes as the library's ``encodable`` ones (the
        argument is taken for the signature's sake)."""

        def plan() -> _Plan[Iterator[list[Any]]]:
            return self._plan_batch_blocks(
                aircraft, methods, errors, handling_qualities, fields, block
            )

        result: Iterator[list[Any]] = self._run(plan, progress)
        return result

    def evaluate_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        nulls: bool = True,
        masked: bool = True,
        handling_qualities: Mapping[str, Any] | None = None,
        jacobian: Iterable[str] | None = None,
        fields: Iterable[str] | None = None,
        errors: str = "raise",
        complex_parts: bool = False,
        progress: bool = False,
    ) -> dict[str, Any]:
        """:func:`drcore.evaluate_columns` over HTTP: ``{group: {field: array}}``, masked
        where a quantity does not exist (or with ``masked=False`` NaN); a bad row raises, or
        with ``errors="collect"`` is a :class:`ProblemError` under ``"errors"``. The HTTP
        contract's columns hold numbers only: a None column is left out (its default
        applies); a None inside a column is a 422, whatever ``nulls``."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_columns(columns, units, methods, {
                "nulls": nulls, "masked": masked, "handling_qualities": handling_qualities,
                "jacobian": jacobian, "fields": fields, "errors": errors,
                "complex_parts": complex_parts,
            })  # fmt: skip

        result: dict[str, Any] = self._run(plan, progress)
        return result

    def sweep(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        handling_qualities: Mapping[str, Any] | None = None,
        fields: Iterable[str] | None = None,
    ) -> dict[str, Any]:
        """:func:`drcore.sweep` over HTTP (at most the server's sweep limit of points)."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_sweep(
                aircraft, parameter, values, methods, handling_qualities, fields
            )

        result: dict[str, Any] = self._run(plan)
        return result

    def sensitivity(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameters: Iterable[str] | None = None,
        methods: Iterable[str] | str = SENSITIVE,
        *,
        units: str | Sequence[str] | NDArray[Any] | None = None,
        progress: bool = False,
    ) -> dict[str, Any]:
        """:func:`drcore.sensitivity` over HTTP: one aircraft's sensitivities, or with
        ``units`` those of columns (from the columnar batch's jacobian)."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_sensitivity(aircraft, parameters, methods, units)

        result: dict[str, Any] = self._run(plan, progress)
        return result

    def mode_shape(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        method: str = "exact",
    ) -> dict[str, Any]:
        """:func:`drcore.mode_shape` over HTTP."""
        result: dict[str, Any] = self._run(lambda: self._plan_mode_shape(aircraft, method))
        return result

    def response(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        initial: Mapping[str, float] | None = None,
        duration_s: float = 30.0,
        num: int = 301,
        model: str = "exact",
        input: Mapping[str, Any] | None = None,
    ) -> dict[str, Any]:
        """:func:`drcore.response` over HTTP."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_response(aircraft, initial, duration_s, num, model, input)

        result: dict[str, Any] = self._run(plan)
        return result

    def examples(self) -> dict[str, dict[str, Any]]:
        """:func:`drcore.examples` over HTTP: the server's worked examples, keyed by id."""
        result: dict[str, dict[str, Any]] = self._run(lambda: self._plan_examples())
        return result

    def sweep_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        handling_qualities: Mapping[str, Any] | None = None,
    ) -> str:
        """:meth:`sweep`'s chart (``POST /v1/dutch-roll/sweep/svg``): the SVG document's
        text."""

        def plan() -> _Plan[str]:
            return self._plan_sweep(
                aircraft, parameter, values, methods, handling_qualities, None, svg=True
            )

        result: str = self._run(plan)
        return result

    def mode_shape_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        method: str = "exact",
    ) -> str:
        """:meth:`mode_shape`'s phasor diagram (``POST /v1/dutch-roll/mode-shape/svg``): the
        SVG document's text."""
        result: str = self._run(lambda: self._plan_mode_shape(aircraft, method, svg=True))
        return result

    def response_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        initial: Mapping[str, float] | None = None,
        duration_s: float = 30.0,
        num: int = 301,
        model: str = "exact",
        input: Mapping[str, Any] | None = None,
    ) -> str:
        """:meth:`response`'s chart (``POST /v1/dutch-roll/response/svg``): the SVG document's
        text."""

        def plan() -> _Plan[str]:
            return self._plan_response(aircraft, initial, duration_s, num, model, input,
                                       svg=True)  # fmt: skip

        result: str = self._run(plan)
        return result

    def yaw_damper(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        gain: float | None = None,
        target: Mapping[str, Any] | None = None,
        washout_s: float | None = None,
        *,
        gain_range: Sequence[float] | None = None,
        model: str = "exact",
        handling_qualities: Mapping[str, Any] | None = None,
        locus_points: int = 51,
    ) -> dict[str, Any]:
        """:func:`drcore.yaw_damper` over HTTP."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_yaw_damper(aircraft, gain, target, washout_s, gain_range, model,
                                         handling_qualities, locus_points)  # fmt: skip

        result: dict[str, Any] = self._run(plan)
        return result

    def yaw_damper_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        gain: float | ArrayLike | None = None,
        target: Mapping[str, Any] | None = None,
        washout_s: float | ArrayLike | None = None,
        *,
        gain_range: Sequence[float] | None = None,
        model: str = "exact",
        handling_qualities: Mapping[str, Any] | None = None,
        locus_points: int = 26,
        errors: str = "raise",
        progress: bool = False,
    ) -> dict[str, Any]:
        """:func:`drcore.yaw_damper_columns` over HTTP (``POST
        /v1/dutch-roll/yaw-damper/columns``, in requests of at most ``max_batch_items``
        rows): the same columns, NaN where null; a bad row raises, or with
        ``errors="collect"`` is a :class:`ProblemError` under ``"errors"``."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_yaw_damper_columns(columns, units, gain, target, washout_s,
                                                 gain_range, model, handling_qualities,
                                                 locus_points, errors)  # fmt: skip

        result: dict[str, Any] = self._run(plan, progress)
        return result

    def requirements(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        handling_qualities: Mapping[str, Any] | None,
        parameters: Iterable[str] | None = None,
        methods: Iterable[str] | str = REQUIREMENTS_METHODS,
    ) -> dict[str, Any]:
        """:func:`drcore.requirements` over HTTP: the Level boundaries along each input."""
        args = (aircraft, handling_qualities, parameters, methods)
        result: dict[str, Any] = self._run(lambda: self._plan_requirements(*args))
        return result

    def uncertainty(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        handling_qualities: Mapping[str, Any] | None,
        uncertain: Mapping[str, Mapping[str, float]],
        samples: int = 100_000,
        seed: int | None = None,
        *,
        correlation: Sequence[Sequence[float]] | Mapping[str, float] | None = None,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        modes: Iterable[str] | str | None = None,
        units: str | Sequence[str] | NDArray[Any] | None = None,
    ) -> dict[str, Any]:
        """:func:`drcore.uncertainty` over HTTP: one aircraft (``POST
        /v1/dutch-roll/uncertainty``, at most the server's ``DRCORE_MAX_SAMPLES`` samples),
        or with ``units`` columns of designs (``/uncertainty/columns``, in requests of at most
        ``max_batch_items`` designs and ``max_samples`` designs times samples, every request
        with the same seed, drawn here when None): the same arrays, NaN where null; a bad
        design raises a :class:`ProblemError` naming its row in the whole fleet."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_uncertainty(aircraft, handling_qualities, uncertain, samples, seed,
                                          correlation, methods, modes, units)  # fmt: skip

        result: dict[str, Any] = self._run(plan)
        return result

    def transfer_functions(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        frequencies_rad_s: Iterable[float] | None = None,
    ) -> dict[str, Any]:
        """:func:`drcore.transfer_functions` over HTTP."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_transfer_functions(aircraft, outputs, inputs, model,
                                                 frequencies_rad_s)  # fmt: skip

        result: dict[str, Any] = self._run(plan)
        return result

    def transfer_functions_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        frequencies_rad_s: Iterable[float] | None = None,
    ) -> str:
        """:meth:`transfer_functions`' Bode plot (``POST
        /v1/dutch-roll/transfer-functions/svg``): the SVG document's text."""

        def plan() -> _Plan[str]:
            return self._plan_transfer_functions(aircraft, outputs, inputs, model,
                                                 frequencies_rad_s, svg=True)  # fmt: skip

        result: str = self._run(plan)
        return result

    def transfer_functions_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        errors: str = "raise",
        *,
        progress: bool = False,
    ) -> dict[str, Any]:
        """:func:`drcore.transfer_functions_columns` over HTTP (``POST
        /v1/dutch-roll/transfer-functions/columns``, in requests of at most
        ``max_batch_items`` rows): the same arrays, NaN where null; a bad row raises, or with
        ``errors="collect"`` is a :class:`ProblemError` under ``"errors"``. A request whose
        rows have no control at all is not sent: its rows are NaN (and their other errors
        unreported)."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_transfer_functions_columns(columns, units, outputs, inputs, model,
                                                         errors)  # fmt: skip

        result: dict[str, Any] = self._run(plan, progress)
        return result


class AsyncClient(_Base):
    """drcore over HTTP for asyncio: :class:`Client`'s methods as coroutines; a batch's
    requests run concurrently (at most ``concurrency`` at once). Takes
    ``transport=httpx.ASGITransport(app=...)`` to call an app in process.

    Examples
    --------
    >>> from drcore.client import AsyncClient
    >>> async def main() -> None:  # doctest: +SKIP
    ...     async with AsyncClient("http://127.0.0.1:8000") as remote:
    ...         print(await remote.mode_shape(drcore.examples()["jet-transport"]))
    """

    def __init__(
        self,
        base_url: str | Sequence[str] = "http://127.0.0.1:8000",
        *,
        api_key: str | None = None,
        timeout: float | httpx.Timeout = 60.0,
        retries: int = 3,
        backoff: float = 0.25,
        max_backoff: float = 8.0,
        max_batch_items: int = DEFAULT_MAX_BATCH_ITEMS,
        concurrency: int = 4,
        cooldown: float = DEFAULT_COOLDOWN_S,
        headers: Mapping[str, str] | None = None,
        transport: httpx.AsyncBaseTransport | None = None,
    ) -> None:
        super().__init__(
            base_url,
            api_key=api_key,
            timeout=timeout,
            retries=retries,
            backoff=backoff,
            max_backoff=max_backoff,
            max_batch_items=max_batch_items,
            concurrency=concurrency,
            cooldown=cooldown,
            headers=headers,
        )
        self._http = httpx.AsyncClient(transport=transport, timeout=self._timeout)

    async def aclose(self) -> None:
        """Close the connections."""
        await self._http.aclose()

    async def __aenter__(self) -> AsyncClient:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.aclose()

    async def _send(self, path: str, body: bytes | None, slot: int, accept: str) -> Any:
        headers = self._headers | {"Accept": accept}
        attempt = 0
        while True:
            i = self._pick(attempt, slot)
            url = self.base_urls[i] + path
            response = None
            try:
                if body is None:
                    response = await self._http.get(url, headers=headers)
                else:
                    response = await self._http.post(url, content=body, headers=headers)
            except httpx.HTTPError as exc:
                self._failed(i, exc)
                if not isinstance(exc, _RETRIED) or attempt >= self.retries:
                    raise TransportError(url, exc, attempt + 1) from exc
            else:
                self._answered(i)
                if response.status_code not in _RETRIED_STATUS or attempt >= self.retries:
                    return self._answer(response)
            await asyncio.sleep(self._delay(attempt, response))
            attempt += 1

    async def _run(self, make: Callable[[], _Plan[T]], progress: bool = False) -> T:
        while True:
            plan = make()
            bar = _Progress(plan) if progress else None
            first = self._slot()
            gate = asyncio.Semaphore(self.concurrency)

            async def send(
                i: int,
                gate: asyncio.Semaphore,
                plan: _Plan[T] = plan,
                bar: _Progress | None = bar,
                first: int = first,
            ) -> Any:
                path, body = plan.requests[i]
                async with gate:
                    try:
                        answer = await self._send(path, body, first + i, plan.accept)
                    except ProblemError as exc:
                        located = _located(plan, i, exc)
                        if located is exc:
                            raise
                        raise located from exc
                    _checked(plan, i, answer)
                if bar is not None:
                    bar.done(i)
                return answer

            calls = [asyncio.ensure_future(send(i, gate)) for i in range(len(plan.requests))]
            try:
                try:
                    answers = list(await asyncio.gather(*calls))
                except BaseException:
                    # One failed (or this call was cancelled): the others are not needed.
                    for call in calls:
                        call.cancel()
                    await asyncio.gather(*calls, return_exceptions=True)
                    raise
            except ProblemError as exc:
                if self._shrink(exc):
                    continue
                raise
            finally:
                if bar is not None:
                    bar.close()
            return plan.finish(answers)

    async def request(self, path: str, body: Mapping[str, Any]) -> Any:
        """:meth:`Client.request`, awaited."""
        return await self._run(lambda: self._plan_single(path, dict(body)))

    async def evaluate(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        handling_qualities: Mapping[str, Any] | None = None,
    ) -> dict[str, Any]:
        """:meth:`Client.evaluate`, awaited."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_evaluate(aircraft, methods, handling_qualities)

        result: dict[str, Any] = await self._run(plan)
        return result

    async def evaluate_batch(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        errors: str = "raise",
        handling_qualities: Mapping[str, Any] | None = None,
        fields: Iterable[str] | None = None,
        progress: bool = False,
    ) -> list[Any]:
        """:meth:`Client.evaluate_batch`, awaited; the requests concurrently."""

        def plan() -> _Plan[list[Any]]:
            return self._plan_batch(aircraft, methods, errors, handling_qualities, fields)

        result: list[Any] = await self._run(plan, progress)
        return result

    async def evaluate_batch_blocks(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        errors: str = "raise",
        handling_qualities: Mapping[str, Any] | None = None,
        fields: Iterable[str] | None = None,
        block: int = 1000,
        encodable: bool = False,
        progress: bool = False,
    ) -> Iterator[list[Any]]:
        """:meth:`Client.evaluate_batch_blocks`, awaited; the requests concurrently."""

        def plan() -> _Plan[Iterator[list[Any]]]:
            return self._plan_batch_blocks(
                aircraft, methods, errors, handling_qualities, fields, block
            )

        result: Iterator[list[Any]] = await self._run(plan, progress)
        return result

    async def evaluate_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        nulls: bool = True,
        masked: bool = True,
        handling_qualities: Mapping[str, Any] | None = None,
        jacobian: Iterable[str] | None = None,
        fields: Iterable[str] | None = None,
        errors: str = "raise",
        complex_parts: bool = False,
        progress: bool = False,
    ) -> dict[str, Any]:
        """:meth:`Client.evaluate_columns`, awaited; the requests concurrently."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_columns(columns, units, methods, {
                "nulls": nulls, "masked": masked, "handling_qualities": handling_qualities,
                "jacobian": jacobian, "fields": fields, "errors": errors,
                "complex_parts": complex_parts,
            })  # fmt: skip

        result: dict[str, Any] = await self._run(plan, progress)
        return result

    async def sweep(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        handling_qualities: Mapping[str, Any] | None = None,
        fields: Iterable[str] | None = None,
    ) -> dict[str, Any]:
        """:meth:`Client.sweep`, awaited."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_sweep(
                aircraft, parameter, values, methods, handling_qualities, fields
            )

        result: dict[str, Any] = await self._run(plan)
        return result

    async def sensitivity(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameters: Iterable[str] | None = None,
        methods: Iterable[str] | str = SENSITIVE,
        *,
        units: str | Sequence[str] | NDArray[Any] | None = None,
        progress: bool = False,
    ) -> dict[str, Any]:
        """:meth:`Client.sensitivity`, awaited; the requests concurrently."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_sensitivity(aircraft, parameters, methods, units)

        result: dict[str, Any] = await self._run(plan, progress)
        return result

    async def mode_shape(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        method: str = "exact",
    ) -> dict[str, Any]:
        """:meth:`Client.mode_shape`, awaited."""
        result: dict[str, Any] = await self._run(lambda: self._plan_mode_shape(aircraft, method))
        return result

    async def response(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        initial: Mapping[str, float] | None = None,
        duration_s: float = 30.0,
        num: int = 301,
        model: str = "exact",
        input: Mapping[str, Any] | None = None,
    ) -> dict[str, Any]:
        """:meth:`Client.response`, awaited."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_response(aircraft, initial, duration_s, num, model, input)

        result: dict[str, Any] = await self._run(plan)
        return result

    async def examples(self) -> dict[str, dict[str, Any]]:
        """:meth:`Client.examples`, awaited."""
        result: dict[str, dict[str, Any]] = await self._run(lambda: self._plan_examples())
        return result

    async def sweep_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        handling_qualities: Mapping[str, Any] | None = None,
    ) -> str:
        """:meth:`Client.sweep_svg`, awaited."""

        def plan() -> _Plan[str]:
            return self._plan_sweep(
                aircraft, parameter, values, methods, handling_qualities, None, svg=True
            )

        result: str = await self._run(plan)
        return result

    async def mode_shape_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        method: str = "exact",
    ) -> str:
        """:meth:`Client.mode_shape_svg`, awaited."""
        result: str = await self._run(lambda: self._plan_mode_shape(aircraft, method, svg=True))
        return result

    async def response_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        initial: Mapping[str, float] | None = None,
        duration_s: float = 30.0,
        num: int = 301,
        model: str = "exact",
        input: Mapping[str, Any] | None = None,
    ) -> str:
        """:meth:`Client.response_svg`, awaited."""

        def plan() -> _Plan[str]:
            return self._plan_response(aircraft, initial, duration_s, num, model, input,
                                       svg=True)  # fmt: skip

        result: str = await self._run(plan)
        return result

    async def yaw_damper(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        gain: float | None = None,
        target: Mapping[str, Any] | None = None,
        washout_s: float | None = None,
        *,
        gain_range: Sequence[float] | None = None,
        model: str = "exact",
        handling_qualities: Mapping[str, Any] | None = None,
        locus_points: int = 51,
    ) -> dict[str, Any]:
        """:meth:`Client.yaw_damper`, awaited."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_yaw_damper(aircraft, gain, target, washout_s, gain_range, model,
                                         handling_qualities, locus_points)  # fmt: skip

        result: dict[str, Any] = await self._run(plan)
        return result

    async def yaw_damper_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        gain: float | ArrayLike | None = None,
        target: Mapping[str, Any] | None = None,
        washout_s: float | ArrayLike | None = None,
        *,
        gain_range: Sequence[float] | None = None,
        model: str = "exact",
        handling_qualities: Mapping[str, Any] | None = None,
        locus_points: int = 26,
        errors: str = "raise",
        progress: bool = False,
    ) -> dict[str, Any]:
        """:meth:`Client.yaw_damper_columns`, awaited; the requests concurrently."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_yaw_damper_columns(columns, units, gain, target, washout_s,
                                                 gain_range, model, handling_qualities,
                                                 locus_points, errors)  # fmt: skip

        result: dict[str, Any] = await self._run(plan, progress)
        return result

    async def requirements(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        handling_qualities: Mapping[str, Any] | None,
        parameters: Iterable[str] | None = None,
        methods: Iterable[str] | str = REQUIREMENTS_METHODS,
    ) -> dict[str, Any]:
        """:meth:`Client.requirements`, awaited."""
        args = (aircraft, handling_qualities, parameters, methods)
        result: dict[str, Any] = await self._run(lambda: self._plan_requirements(*args))
        return result

    async def uncertainty(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        handling_qualities: Mapping[str, Any] | None,
        uncertain: Mapping[str, Mapping[str, float]],
        samples: int = 100_000,
        seed: int | None = None,
        *,
        correlation: Sequence[Sequence[float]] | Mapping[str, float] | None = None,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        modes: Iterable[str] | str | None = None,
        units: str | Sequence[str] | NDArray[Any] | None = None,
    ) -> dict[str, Any]:
        """:meth:`Client.uncertainty`, awaited."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_uncertainty(aircraft, handling_qualities, uncertain, samples, seed,
                                          correlation, methods, modes, units)  # fmt: skip

        result: dict[str, Any] = await self._run(plan)
        return result

    async def transfer_functions(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        frequencies_rad_s: Iterable[float] | None = None,
    ) -> dict[str, Any]:
        """:meth:`Client.transfer_functions`, awaited."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_transfer_functions(aircraft, outputs, inputs, model,
                                                 frequencies_rad_s)  # fmt: skip

        result: dict[str, Any] = await self._run(plan)
        return result

    async def transfer_functions_svg(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        frequencies_rad_s: Iterable[float] | None = None,
    ) -> str:
        """:meth:`Client.transfer_functions_svg`, awaited."""

        def plan() -> _Plan[str]:
            return self._plan_transfer_functions(aircraft, outputs, inputs, model,
                                                 frequencies_rad_s, svg=True)  # fmt: skip

        result: str = await self._run(plan)
        return result

    async def transfer_functions_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        errors: str = "raise",
        *,
        progress: bool = False,
    ) -> dict[str, Any]:
        """:meth:`Client.transfer_functions_columns`, awaited; the requests concurrently."""

        def plan() -> _Plan[dict[str, Any]]:
            return self._plan_transfer_functions_columns(columns, units, outputs, inputs, model,
                                                         errors)  # fmt: skip

        result: dict[str, Any] = await self._run(plan, progress)
        return result
