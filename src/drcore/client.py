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

The answers are the library's: the same dicts, and for columns the same structure, dtypes and
masks (complex ``{"re", "im"}`` pairs become complex arrays, ``null`` a masked entry, booleans
bool arrays, decoded generically so that new columns need no change here). A problem from the
service raises :class:`ProblemError`, a :class:`drcore.DrcoreError` (so a ``ValueError``, like
the library's :class:`drcore.InputError`), with its status, type, detail and errors.

A columnar or row batch longer than the server's item limit (``max_batch_items``, the server's
default 10,000; a 413 naming a smaller limit lowers it) is split into requests, sent at most
``concurrency`` at a time (threads in :class:`Client`, tasks in :class:`AsyncClient`), spread
round-robin over every base URL given, and joined in order. Every request is retried, with
exponential backoff, on a connection error, a timeout and a 503 (or a proxy's 502 or 504, its
word for a connection error behind it): the evaluations are pure, so a
retry is safe; a retry goes to the next base URL.

httpx comes with the ``client`` extra (``pip install 'drcore[client]'``); ``import drcore`` does
not import this module.

Extension point: :meth:`Client.request` posts any JSON body to any path with the same retries
and problems; the engineer's-questions endpoints (sensitivities, handling-quality levels) get
typed wrappers beside :meth:`Client.evaluate` when the library has them, each a two-line
``_Plan`` as below. Until then, ``**options`` of every method are sent as further request fields
(``handling_qualities={...}`` once the server takes it).
"""

from __future__ import annotations

import asyncio
import json
import re
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.errors import DrcoreError, InputError
from drcore.inputs import Aircraft
from drcore.outputs import DEFAULT_METHODS, WARNING_CODES

try:
    import httpx
except ImportError as exc:  # pragma: no cover - the client extra is not installed
    raise ImportError("drcore.client needs httpx: pip install 'drcore[client]'") from exc

__all__ = ["DEFAULT_MAX_BATCH_ITEMS", "AsyncClient", "Client", "ProblemError"]

DEFAULT_MAX_BATCH_ITEMS = 10_000
"""The server's default item limit per batch (``DRCORE_MAX_BATCH_ITEMS``)."""

_BATCH = "/v1/dutch-roll/batch"
_LIMIT = re.compile(r"at most (\d+) aircraft")
_RETRIED_STATUS = frozenset((502, 503, 504))
_RETRIED = (httpx.NetworkError, httpx.TimeoutException, httpx.RemoteProtocolError)
T = TypeVar("T")


class ProblemError(DrcoreError):
    """The service answered a problem (RFC 9457) instead of a result.

    Attributes
    ----------
    status : int
        The HTTP status (422 for invalid input, 413 over a limit, 401, 503...).
    type, title, detail : str
        The problem's fields.
    errors : list of dict
        ``{"loc", "msg"}`` naming each bad field.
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


def _loads(data: bytes) -> Any:
    try:
        import orjson  # the service's parser, three times as fast on large answers
    except ImportError:  # pragma: no cover - a client without the service extra
        return json.loads(data)
    return orjson.loads(data)


def _default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serializable")


def _dumps(body: Any) -> bytes:
    try:
        import orjson  # writes numpy arrays natively: a tenth of the time of tolist and json
    except ImportError:  # pragma: no cover - a client without the service extra
        return json.dumps(body, default=_default, separators=(",", ":")).encode()
    return orjson.dumps(body, default=_default, option=orjson.OPT_SERIALIZE_NUMPY)


def _methods(methods: Iterable[str] | str) -> list[str]:
    return [methods] if isinstance(methods, str) else list(methods)


def _aircraft(a: Aircraft | Mapping[str, Any]) -> dict[str, Any]:
    return a.to_dict() if isinstance(a, Aircraft) else dict(a)


def _problem_of(response: httpx.Response) -> ProblemError:
    try:
        body = _loads(response.content)
    except ValueError:
        body = None
    if not isinstance(body, dict) or "status" not in body:
        text = response.text[:200]
        body = {"status": response.status_code, "title": response.reason_phrase, "detail": text}
    return ProblemError(body)


# --- columns: numpy in, JSON lists out; JSON columns in, numpy out ------------------------------


def _decode_column(value: Any) -> NDArray[Any]:
    """One JSON column as the library's array: ``{"re", "im"}`` complex, null masked (over
    zeros, as the library masks), booleans a bool array."""
    if isinstance(value, dict):
        re_ = np.array(value["re"], dtype=np.float64)
        im = np.array(value["im"], dtype=np.float64)
        missing = np.isnan(re_) | np.isnan(im)
        data = re_ + 1j * im
        data[missing] = 0
        return np.ma.MaskedArray(data, mask=missing)
    first = next((v for v in value if v is not None), None)
    if isinstance(first, bool):
        if any(v is None for v in value):
            flags = np.array([bool(v) for v in value])
            return np.ma.MaskedArray(flags, mask=np.array([v is None for v in value]))
        return np.array(value, dtype=np.bool_)
    floats = np.array(value, dtype=np.float64)  # null -> NaN
    missing = np.isnan(floats)
    floats[missing] = 0
    return np.ma.MaskedArray(floats, mask=missing)


_GROUPS = ("other_modes", "ratios", "plausibility")


def _decode_columns(answer: Any) -> dict[str, dict[str, NDArray[Any]]]:
    """The answer's groups as the library's: the methods' (under ``columns``), then the other
    modes', the ratios' and the plausibility's (beside it)."""
    groups = {**answer["columns"], **{g: answer[g] for g in _GROUPS if g in answer}}
    return {
        group: {name: _decode_column(col) for name, col in fields.items()}
        for group, fields in groups.items()
    }


def _row_problem(error: Mapping[str, Any]) -> dict[str, Any]:
    """A row error of the columnar answer as the problem the library's InputError would be."""
    item = {"loc": error["loc"], "msg": error["msg"]}
    return {"type": "urn:drcore:problem:invalid-input", "title": "Invalid input",
            "status": 422, "detail": error["msg"], "errors": [item]}  # fmt: skip


def _length(fields: Mapping[str, NDArray[Any]]) -> int:
    return len(next(iter(fields.values()))) if fields else 0


def _field_order(names: Iterable[str]) -> list[str]:
    """Every field once, the mode-result fields first as they came, then the warnings in the
    library's order of codes."""
    seen = list(dict.fromkeys(names))
    codes = [f"warn_{c}" for c in WARNING_CODES]
    plain = [n for n in seen if not n.startswith("warn_")]
    known = [c for c in codes if c in seen]
    return plain + known + [n for n in seen if n.startswith("warn_") and n not in codes]


def _join(parts: Sequence[dict[str, dict[str, NDArray[Any]]]]) -> dict[str, dict[str, Any]]:
    """Consecutive parts' columns end to end. A warning column that one part lacks (the library
    answers ``warn_<code>`` only where some row has it) is False over that part."""
    if len(parts) == 1:
        return parts[0]
    out: dict[str, dict[str, Any]] = {}
    for method in parts[0]:
        names = _field_order(name for p in parts for name in p[method])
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
        names = _field_order(name for _, g in groups for name in g[method])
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


# --- plans: what a call sends, and how its answers become the library's result ------------------


@dataclass(frozen=True, slots=True)
class _Plan(Generic[T]):
    """The requests of one call (path, JSON body), and the result of their answers in order."""

    requests: list[tuple[str, bytes]]
    finish: Callable[[list[Any]], T]
    check: Callable[[int, Any], None] | None = None
    """Called with each answer (and its request's position) as it arrives: raises to fail
    the call at once, the other requests cancelled."""


def _checked(plan: _Plan[Any], i: int, answer: Any) -> Any:
    if plan.check is not None:
        plan.check(i, answer)
    return answer


class _Base:
    """What the two clients share: settings, the plans of each call, retries' delays."""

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
        headers: Mapping[str, str] | None = None,
    ) -> None:
        urls = [base_url] if isinstance(base_url, str) else list(base_url)
        if not urls:
            raise InputError("base_url", "at least one URL", "an empty list")
        self.base_urls = [u.rstrip("/") for u in urls]
        self.retries = int(retries)
        self.backoff = float(backoff)
        self.max_backoff = float(max_backoff)
        self.max_batch_items = int(max_batch_items)
        self.concurrency = max(1, int(concurrency))
        self._timeout = timeout
        self._headers = {"Content-Type": "application/json", "Accept": "application/json"}
        if api_key is not None:
            self._headers["Authorization"] = f"Bearer {api_key}"
        self._headers.update(headers or {})
        self._next = 0

    def _url(self, path: str, attempt: int, slot: int) -> str:
        return self.base_urls[(slot + attempt) % len(self.base_urls)] + path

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
        if response.is_success:
            return _loads(response.content)
        raise _problem_of(response)

    def _shrink(self, exc: ProblemError) -> bool:
        """Lower the item limit to a 413's (``at most N aircraft``); whether it did."""
        found = _LIMIT.search(exc.detail) if exc.status == 413 else None
        if found is None or not 0 < int(found.group(1)) < self.max_batch_items:
            return False
        self.max_batch_items = int(found.group(1))
        return True

    # The plans: one per entry point. A new endpoint (sensitivity, levels) is one more.

    def _plan_single(self, path: str, body: dict[str, Any]) -> _Plan[Any]:
        return _Plan([(path, _dumps(body))], lambda answers: answers[0])

    def _plan_evaluate(
        self, aircraft: Aircraft | Mapping[str, Any], methods: Iterable[str] | str, options: Any
    ) -> _Plan[Any]:
        body = {**_aircraft(aircraft), "methods": _methods(methods), **options}
        return self._plan_single("/v1/dutch-roll", body)

    def _plan_sweep(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str,
        options: Any,
    ) -> _Plan[Any]:
        points = np.asarray(values, dtype=np.float64).ravel()
        body = {
            "aircraft": _aircraft(aircraft),
            "parameter": parameter,
            "values": points,
            "methods": _methods(methods),
            **options,
        }
        return self._plan_single("/v1/dutch-roll/sweep", body)

    def _plan_transfer_functions(
        self, aircraft: Aircraft | Mapping[str, Any], options: dict[str, Any]
    ) -> _Plan[Any]:
        given = {k: v for k, v in options.items() if v is not None}
        if "frequencies_rad_s" in given:
            given["frequencies_rad_s"] = np.asarray(given["frequencies_rad_s"], dtype=np.float64)
        body = {**_aircraft(aircraft), **given}
        return self._plan_single("/v1/dutch-roll/transfer-functions", body)

    def _plan_batch(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str,
        errors: str,
        options: Any,
    ) -> _Plan[list[Any]]:
        if errors not in ("raise", "collect"):
            raise InputError("errors", "'raise' or 'collect'", repr(errors))
        rows = [_aircraft(a) for a in aircraft]
        chosen = _methods(methods)
        step = self.max_batch_items
        requests = [
            (_BATCH, _dumps({"aircraft": rows[i : i + step], "methods": chosen, **options}))
            for i in range(0, max(len(rows), 1), step)
        ]

        def finish(answers: list[Any]) -> list[Any]:
            out: list[Any] = []
            for answer in answers:
                for item in answer["results"]:
                    is_error = isinstance(item, dict) and item.keys() == {"error"}
                    out.append(ProblemError(item["error"], len(out)) if is_error else item)
            if errors == "raise":
                first = next((x for x in out if isinstance(x, ProblemError)), None)
                if first is not None:
                    raise first
            return out

        return _Plan(requests, finish)

    def _plan_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any],
        methods: Iterable[str] | str,
        options: Any,
    ) -> _Plan[dict[str, Any]]:
        arrays, n = _column_arrays(columns)
        if isinstance(units, str):
            groups: list[tuple[str, NDArray[np.intp] | None]] = [(units, None)]
        else:
            per_row = np.asarray(units).astype(str).ravel()
            if per_row.shape[0] != n:
                raise InputError("units", f"one per row ({n})", f"{per_row.shape[0]} units")
            groups = [(str(u), np.flatnonzero(per_row == u)) for u in np.unique(per_row)]
        chosen = _methods(methods)
        options = dict(options)
        collect = options.pop("errors", "raise") == "collect"
        step = self.max_batch_items
        requests: list[tuple[str, bytes]] = []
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
                body = {"columns": body_columns, "units": unit, "methods": chosen, **options}
                requests.append((_BATCH, _dumps(body)))
            spans.append(len(starts))

        def check(i: int, answer: Any) -> None:
            if answer.get("row_errors") and not collect:
                e = answer["row_errors"][0]
                raise ProblemError(_row_problem(e), int(places[i][e["row"]]))

        def finish(answers: list[Any]) -> dict[str, Any]:
            errors = {
                int(at[e["row"]]): ProblemError(_row_problem(e), int(at[e["row"]]))
                for a, at in zip(answers, places, strict=True)
                for e in a.get("row_errors", ())
            }
            if errors and not collect:
                raise errors[min(errors)]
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
            if collect:
                result["errors"] = dict(sorted(errors.items()))
            return result

        return _Plan(requests, finish, check)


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
        502 or 504).
    backoff, max_backoff : float
        The delay before retry k is ``backoff * 2**k`` seconds, at most ``max_backoff`` (or the
        503's ``Retry-After``, at most ``max_backoff``).
    max_batch_items : int
        The server's limit of aircraft per batch: longer batches are split into requests of at
        most this many (a 413 naming a smaller limit lowers it).
    concurrency : int
        Requests of one call in flight at once (threads).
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

    def _post(self, path: str, body: bytes, slot: int) -> Any:
        attempt = 0
        while True:
            response = None
            try:
                response = self._http.post(
                    self._url(path, attempt, slot), content=body, headers=self._headers
                )
            except _RETRIED:
                if attempt >= self.retries:
                    raise
            else:
                if response.status_code not in _RETRIED_STATUS or attempt >= self.retries:
                    return self._answer(response)
            time.sleep(self._delay(attempt, response))
            attempt += 1

    def _run(self, make: Callable[[], _Plan[T]]) -> T:
        while True:
            plan = make()
            first = self._slot()
            jobs = [(path, body, first + i) for i, (path, body) in enumerate(plan.requests)]
            try:
                if len(jobs) == 1:
                    answers = [_checked(plan, 0, self._post(*jobs[0]))]
                else:
                    workers = min(self.concurrency, len(jobs))
                    with ThreadPoolExecutor(workers, thread_name_prefix="drcore-client") as pool:
                        answers = list(
                            pool.map(lambda ij, p=plan: _checked(p, ij[0], self._post(*ij[1])),
                                     enumerate(jobs))
                        )  # fmt: skip
            except ProblemError as exc:
                if self._shrink(exc):
                    continue
                raise
            return plan.finish(answers)

    def request(self, path: str, body: Mapping[str, Any]) -> Any:
        """POST ``body`` as JSON to ``path`` (``"/v1/dutch-roll/sensitivity"``) with the
        client's retries; the parsed answer, or :class:`ProblemError`. The extension point for
        endpoints this client does not wrap yet."""
        return self._run(lambda: self._plan_single(path, dict(body)))

    def evaluate(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        **options: Any,
    ) -> dict[str, Any]:
        """:func:`drcore.evaluate` over HTTP: one aircraft's report."""
        result: dict[str, Any] = self._run(lambda: self._plan_evaluate(aircraft, methods, options))
        return result

    def evaluate_batch(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        errors: str = "raise",
        **options: Any,
    ) -> list[Any]:
        """:func:`drcore.evaluate_batch` over HTTP: reports in order; with
        ``errors="collect"`` a :class:`ProblemError` in place of each invalid aircraft."""
        return self._run(lambda: self._plan_batch(aircraft, methods, errors, options))

    def evaluate_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        methods: Iterable[str] | str = DEFAULT_METHODS,
        **options: Any,
    ) -> dict[str, dict[str, Any]]:
        """:func:`drcore.evaluate_columns` over HTTP: ``{group: {field: array}}``, masked
        where a quantity does not exist; ``fields=`` and ``errors=`` as the library's (a bad
        row raises, or with ``errors="collect"`` is a :class:`ProblemError` under ``"errors"``).
        The HTTP contract's columns hold numbers only: a None column is left out (its default
        applies); a None inside a column is a 422."""
        return self._run(lambda: self._plan_columns(columns, units, methods, options))

    def sweep(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        **options: Any,
    ) -> dict[str, Any]:
        """:func:`drcore.sweep` over HTTP (at most the server's sweep limit of points)."""
        plan = lambda: self._plan_sweep(aircraft, parameter, values, methods, options)  # noqa: E731
        result: dict[str, Any] = self._run(plan)
        return result

    def transfer_functions(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        frequencies_rad_s: ArrayLike | None = None,
    ) -> dict[str, Any]:
        """:func:`drcore.transfer_functions` over HTTP: the same answer, as a dict."""
        options = {"outputs": None if outputs is None else list(outputs),
                   "inputs": None if inputs is None else list(inputs), "model": model,
                   "frequencies_rad_s": frequencies_rad_s}  # fmt: skip
        result: dict[str, Any] = self._run(lambda: self._plan_transfer_functions(aircraft, options))
        return result


class AsyncClient(_Base):
    """drcore over HTTP for asyncio: :class:`Client`'s methods as coroutines; a batch's
    requests run concurrently (at most ``concurrency`` at once). Takes
    ``transport=httpx.ASGITransport(app=...)`` to call an app in process."""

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

    async def _post(self, path: str, body: bytes, slot: int) -> Any:
        attempt = 0
        while True:
            response = None
            try:
                response = await self._http.post(
                    self._url(path, attempt, slot), content=body, headers=self._headers
                )
            except _RETRIED:
                if attempt >= self.retries:
                    raise
            else:
                if response.status_code not in _RETRIED_STATUS or attempt >= self.retries:
                    return self._answer(response)
            await asyncio.sleep(self._delay(attempt, response))
            attempt += 1

    async def _run(self, make: Callable[[], _Plan[T]]) -> T:
        while True:
            plan = make()
            first = self._slot()
            gate = asyncio.Semaphore(self.concurrency)

            async def send(
                i: int,
                path: str,
                body: bytes,
                slot: int,
                gate: asyncio.Semaphore,
                plan: _Plan[T] = plan,
            ) -> Any:
                async with gate:
                    return _checked(plan, i, await self._post(path, body, slot))

            calls = [
                asyncio.ensure_future(send(i, path, body, first + i, gate))
                for i, (path, body) in enumerate(plan.requests)
            ]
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
            return plan.finish(answers)

    async def request(self, path: str, body: Mapping[str, Any]) -> Any:
        """:meth:`Client.request`, awaited."""
        return await self._run(lambda: self._plan_single(path, dict(body)))

    async def evaluate(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        **options: Any,
    ) -> dict[str, Any]:
        """:meth:`Client.evaluate`, awaited."""
        plan = lambda: self._plan_evaluate(aircraft, methods, options)  # noqa: E731
        result: dict[str, Any] = await self._run(plan)
        return result

    async def evaluate_batch(
        self,
        aircraft: Sequence[Aircraft | Mapping[str, Any]],
        methods: Iterable[str] | str = DEFAULT_METHODS,
        *,
        errors: str = "raise",
        **options: Any,
    ) -> list[Any]:
        """:meth:`Client.evaluate_batch`, awaited; the requests concurrently."""
        return await self._run(lambda: self._plan_batch(aircraft, methods, errors, options))

    async def evaluate_columns(
        self,
        columns: Mapping[str, ArrayLike | None],
        units: str | Sequence[str] | NDArray[Any] = "imperial",
        methods: Iterable[str] | str = DEFAULT_METHODS,
        **options: Any,
    ) -> dict[str, dict[str, Any]]:
        """:meth:`Client.evaluate_columns`, awaited; the requests concurrently."""
        return await self._run(lambda: self._plan_columns(columns, units, methods, options))

    async def sweep(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        parameter: str,
        values: ArrayLike,
        methods: Iterable[str] | str = DEFAULT_METHODS,
        **options: Any,
    ) -> dict[str, Any]:
        """:meth:`Client.sweep`, awaited."""
        plan = lambda: self._plan_sweep(aircraft, parameter, values, methods, options)  # noqa: E731
        result: dict[str, Any] = await self._run(plan)
        return result

    async def transfer_functions(
        self,
        aircraft: Aircraft | Mapping[str, Any],
        outputs: Iterable[str] | None = None,
        inputs: Iterable[str] | None = None,
        model: str = "exact",
        frequencies_rad_s: ArrayLike | None = None,
    ) -> dict[str, Any]:
        """:meth:`Client.transfer_functions`, awaited."""
        options = {"outputs": None if outputs is None else list(outputs),
                   "inputs": None if inputs is None else list(inputs), "model": model,
                   "frequencies_rad_s": frequencies_rad_s}  # fmt: skip
        plan = lambda: self._plan_transfer_functions(aircraft, options)  # noqa: E731
        result: dict[str, Any] = await self._run(plan)
        return result
