"""drcore.client against the real server and in process (httpx.ASGITransport): the library's
answers, batches split and joined, retries, several base URLs, problems as ProblemError."""

from __future__ import annotations

import asyncio
import subprocess
import sys
from collections.abc import Awaitable, Callable, Iterator
from typing import Any

import httpx
import numpy as np
import pytest

import drcore
from drcore.client import AsyncClient, Client, ProblemError
from service.config import Settings
from service.main import create_app
from tests.service.live import LiveServer, free_port

N = 25


@pytest.fixture(scope="module")
def live() -> Iterator[LiveServer]:
    with LiveServer() as server:
        yield server


def _columns(n: int = N) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    cols: dict[str, Any] = {
        k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")
    }
    cols.update(jet["derivatives"])
    # Through C_l,pbar = 0 (the improved formulas' division by zero: masked) and past it.
    cols["Cl_pbar"] = np.linspace(-0.9, 0.06, n)
    cols["Cl_pbar"][n // 2] = 0.0
    cols["ixx"] = np.linspace(0.5e5, 3e5, n)
    return cols


def _asgi(**settings: Any) -> httpx.ASGITransport:
    return httpx.ASGITransport(app=create_app(Settings(**settings)))


class _Blocking:
    """The async client called synchronously, each call on a fresh in-process app."""

    def __init__(self, **kw: Any) -> None:
        self.kw = kw

    def __getattr__(self, name: str) -> Callable[..., Any]:
        def call(*args: Any, **kwargs: Any) -> Any:
            async def run() -> Any:
                async with AsyncClient("http://drcore", transport=_asgi(), **self.kw) as c:
                    method: Callable[..., Awaitable[Any]] = getattr(c, name)
                    return await method(*args, **kwargs)

            return asyncio.run(run())

        return call


@pytest.fixture(params=["library", "client", "async-asgi"])
def engine(request: pytest.FixtureRequest, live: LiveServer) -> Iterator[Any]:
    """The one line that changes: the library, the client on the real server, the async client
    in process. Small item limits make the clients split the columns into several requests."""
    if request.param == "library":
        yield drcore
    elif request.param == "client":
        with Client(live.base, max_batch_items=10) as client:
            yield client
    else:
        yield _Blocking(max_batch_items=7)


def assert_same_columns(got: dict[str, Any], want: dict[str, Any]) -> None:
    """The same methods, fields, types, dtypes, masks and values (bit for bit)."""
    assert list(got) == list(want)
    for method in want:
        assert list(got[method]) == list(want[method]), method
        for name, a in want[method].items():
            b = got[method][name]
            assert type(b) is type(a), (method, name, type(b))
            assert b.dtype == a.dtype, (method, name)
            assert np.array_equal(np.ma.getmaskarray(b), np.ma.getmaskarray(a)), (method, name)
            assert np.array_equal(np.ma.getdata(b), np.ma.getdata(a)), (method, name)


def test_the_same_checks_on_the_library_and_on_the_client(engine: Any, jet: dict[str, Any]) -> None:
    # One aircraft: the paper's jet transport.
    report = engine.evaluate(jet)
    ev = report["methods"]["exact"]["eigenvalue"]
    assert (round(ev["re"], 5), round(ev["im"], 5)) == (-0.00963, 0.11127)
    assert report["methods"]["exact"]["time_to_double_s"] is None
    assert [w["code"] for w in report["warnings"]] == ["traditional_outside_validity"]
    assert report == drcore.evaluate(jet)
    assert engine.evaluate(drcore.Aircraft.from_dict(jet)) == report
    assert engine.evaluate(jet, ["full"]) == drcore.evaluate(jet, ["full"])

    # Rows, one of them invalid.
    rows = [jet, {**jet, "span": -1.0}, drcore.examples()["light-airplane"]]
    with pytest.raises(ValueError) as raised:
        engine.evaluate_batch(rows)
    assert isinstance(raised.value, drcore.DrcoreError)
    assert raised.value.index == 1  # type: ignore[attr-defined]
    collected = engine.evaluate_batch(rows, errors="collect")
    assert isinstance(collected[1], drcore.DrcoreError) and collected[1].index == 1
    want = drcore.evaluate_batch([rows[0], rows[2]])
    assert [collected[0], collected[2]] == want

    # Columns: the structure, dtypes and masks of the library, through a masked row.
    columns = _columns()
    got = engine.evaluate_columns(columns, "imperial", ["exact", "traditional", "improved"])
    assert_same_columns(got, drcore.evaluate_columns(columns, "imperial"))
    improved = got["improved"]
    assert isinstance(improved["damping_ratio"], np.ma.MaskedArray)
    assert improved["eigenvalue"].dtype == np.complex128
    assert improved["within_validity"].dtype == np.bool_
    assert improved["eigenvalue"].mask[N // 2] and not improved["eigenvalue"].mask[0]
    assert np.ma.getdata(improved["eigenvalue"])[N // 2] == 0  # zeros under the mask
    assert improved["warn_not_evaluable"][N // 2]

    # One unit per row.
    units = np.where(np.arange(N) % 3 == 0, "si", "imperial")
    got = engine.evaluate_columns(columns, units, "exact")
    assert_same_columns(got, drcore.evaluate_columns(columns, units, "exact"))

    # A sweep.
    values = [1.0e5, 1.5e5, 2.3e5]
    assert engine.sweep(jet, "ixx", values) == drcore.sweep(jet, "ixx", values)

    # Bad input: a ValueError, a DrcoreError, naming the field.
    with pytest.raises(drcore.DrcoreError, match="span"):
        engine.evaluate({**jet, "span": 0.0})
    with pytest.raises(ValueError, match="Cl_pbar"):
        engine.evaluate_columns({**columns, "Cl_pbar": np.full(N, np.inf)}, "imperial")


def test_a_problem_carries_status_type_detail_and_errors(live: LiveServer, jet: Any) -> None:
    with Client(live.base) as client, pytest.raises(ProblemError) as raised:
        client.evaluate({**jet, "weight": 1.0, "mass": 2.0})
    problem = raised.value
    assert problem.status == 422
    assert problem.type == "urn:drcore:problem:invalid-input"
    assert problem.detail and problem.title
    assert problem.errors and all({"loc", "msg"} <= e.keys() for e in problem.errors)
    assert problem.problem["status"] == 422
    assert isinstance(problem, drcore.DrcoreError) and isinstance(problem, ValueError)


class _Recording(httpx.AsyncBaseTransport):
    """In front of a transport: the requests' hosts, and the most in flight at once."""

    def __init__(
        self, inner: httpx.AsyncBaseTransport, delay: float = 0.0, first: float = -1
    ) -> None:
        self.inner = inner
        self.delay = delay
        self.first = delay if first < 0 else first  # the delay of the first request
        self.hosts: list[str] = []
        self.in_flight = self.most = 0

    async def handle_async_request(self, request: httpx.Request) -> httpx.Response:
        self.hosts.append(request.url.host)
        self.in_flight += 1
        self.most = max(self.most, self.in_flight)
        try:
            await asyncio.sleep(self.first if len(self.hosts) == 1 else self.delay)
            return await self.inner.handle_async_request(request)
        finally:
            self.in_flight -= 1


@pytest.mark.anyio
async def test_a_problem_cancels_the_calls_other_requests() -> None:
    columns = _columns(60)
    columns["span"] = np.full(60, 120.0)
    columns["span"][5] = -1.0  # in the first of six requests
    transport = _Recording(_asgi(), delay=2.0, first=0.0)
    async with AsyncClient("http://drcore", transport=transport, max_batch_items=10) as client:
        started = asyncio.get_running_loop().time()
        with pytest.raises(ProblemError) as raised:
            await client.evaluate_columns(columns, "imperial")
        assert raised.value.status == 422
        assert asyncio.get_running_loop().time() - started < 1.5  # not waiting for the others
        assert transport.in_flight == 0  # cancelled
    assert len(transport.hosts) <= 5  # the first four, and the one let in as the first ended


@pytest.mark.anyio
async def test_a_long_batch_is_split_sent_concurrently_over_every_url_and_joined() -> None:
    columns = _columns(103)
    transport = _Recording(_asgi(), delay=0.02)
    urls = ["http://replica-a", "http://replica-b", "http://replica-c"]
    async with AsyncClient(urls, transport=transport, max_batch_items=10, concurrency=4) as client:
        got = await client.evaluate_columns(columns, "imperial")
        assert_same_columns(got, drcore.evaluate_columns(columns, "imperial"))
        assert len(transport.hosts) == 11
        assert transport.most == 4  # concurrently, and no more than asked
        assert {h: transport.hosts.count(h) for h in set(transport.hosts)} == {
            "replica-a": 4,
            "replica-b": 4,
            "replica-c": 3,
        }
        rows = [drcore.examples()["jet-transport"]] * 23
        reports = await client.evaluate_batch(rows)
        assert reports == drcore.evaluate_batch(rows)
        assert len(transport.hosts) == 14


@pytest.mark.anyio
async def test_the_servers_smaller_limit_is_read_from_its_413() -> None:
    columns = _columns(12)
    transport = _Recording(_asgi(max_batch_items=5))
    async with AsyncClient("http://drcore", transport=transport) as client:
        got = await client.evaluate_columns(columns, "imperial")
        assert client.max_batch_items == 5
    assert_same_columns(got, drcore.evaluate_columns(columns, "imperial"))
    assert len(transport.hosts) == 1 + 3  # the refused whole, then three parts


class _Flaky(httpx.AsyncBaseTransport):
    """Fails the first ``failures`` requests (a refused connection, or a 503), then passes."""

    def __init__(self, inner: httpx.AsyncBaseTransport, failures: int, kind: str) -> None:
        self.inner, self.failures, self.kind, self.calls = inner, failures, kind, 0

    async def handle_async_request(self, request: httpx.Request) -> httpx.Response:
        self.calls += 1
        if self.calls <= self.failures:
            if self.kind == "connect":
                raise httpx.ConnectError("refused", request=request)
            status = int(self.kind)
            body = b'{"type":"about:blank","title":"Busy","status":%d,"detail":"busy","errors":[]}'
            headers = {"content-type": "application/problem+json", "retry-after": "0"}
            return httpx.Response(status, content=body % status, headers=headers)
        return await self.inner.handle_async_request(request)


@pytest.mark.anyio
@pytest.mark.parametrize("kind", ["connect", "503", "502", "504"])
async def test_connection_errors_and_503_are_retried_with_backoff(kind: str, jet: Any) -> None:
    flaky = _Flaky(_asgi(), 2, kind)
    async with AsyncClient("http://drcore", transport=flaky, retries=2, backoff=0.01) as client:
        assert await client.evaluate(jet) == drcore.evaluate(jet)
    assert flaky.calls == 3
    flaky = _Flaky(_asgi(), 3, kind)
    async with AsyncClient("http://drcore", transport=flaky, retries=2, backoff=0.01) as client:
        expected = httpx.ConnectError if kind == "connect" else ProblemError
        with pytest.raises(expected):
            await client.evaluate(jet)
    assert flaky.calls == 3


def test_a_dead_replica_is_passed_over(live: LiveServer, jet: Any) -> None:
    dead = f"http://127.0.0.1:{free_port()}"
    with Client([dead, live.base], retries=1, backoff=0.01, timeout=5) as client:
        for _ in range(3):  # whichever URL a call starts on
            assert client.evaluate(jet) == drcore.evaluate(jet)
        columns = _columns(30)
        client.max_batch_items = 8
        assert_same_columns(
            client.evaluate_columns(columns, "imperial"),
            drcore.evaluate_columns(columns, "imperial"),
        )


@pytest.mark.anyio
async def test_the_async_client_on_the_real_server(live: LiveServer) -> None:
    columns = _columns(40)
    async with AsyncClient(live.base, max_batch_items=9) as client:
        got = await client.evaluate_columns(columns, "si", ["exact", "full"])
    assert_same_columns(got, drcore.evaluate_columns(columns, "si", ["exact", "full"]))


@pytest.mark.anyio
async def test_the_api_key_is_sent(jet: Any) -> None:
    async with AsyncClient("http://drcore", transport=_asgi(api_keys=["s3cret"])) as client:
        with pytest.raises(ProblemError) as raised:
            await client.evaluate(jet)
        assert raised.value.status == 401
    keyed = AsyncClient("http://drcore", transport=_asgi(api_keys=["s3cret"]), api_key="s3cret")
    async with keyed as client:
        assert await client.evaluate(jet) == drcore.evaluate(jet)


@pytest.mark.anyio
async def test_request_posts_any_endpoint(jet: Any) -> None:
    """The extension point for endpoints without a wrapper yet."""
    async with AsyncClient("http://drcore", transport=_asgi()) as client:
        assert await client.request("/v1/dutch-roll", jet) == drcore.evaluate(jet)
        with pytest.raises(ProblemError) as raised:
            await client.request("/v1/no-such-endpoint", {})
        assert raised.value.status in (404, 405)


def test_drcore_imports_without_httpx() -> None:
    code = (
        "import sys; sys.modules['httpx'] = None\n"
        "import drcore; assert 'drcore.client' not in sys.modules\n"
        "drcore.evaluate(drcore.examples()['jet-transport'])\n"
        "try:\n    import drcore.client\nexcept ImportError as e:\n    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "pip install 'drcore[client]'" in out.stdout


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


def test_new_columns_are_decoded_generically_and_joined() -> None:
    """Columns the client has never heard of: complex pairs, nulls, booleans, a new warning."""
    from drcore.client import _decode_columns, _join

    first = _decode_columns(
        {
            "columns": {
                "exact": {
                    "new_complex": {"re": [1.0, None], "im": [2.0, None]},
                    "new_float": [None, 3.5],
                    "new_flag": [True, False],
                    "warn_new_code": [False, True],
                }
            }
        }
    )
    second = _decode_columns(
        {
            "columns": {
                "exact": {
                    "new_complex": {"re": [5.0], "im": [-1.0]},
                    "new_float": [7.0],
                    "new_flag": [True],
                }
            }
        }
    )
    joined = _join([first, second])["exact"]
    assert list(joined) == ["new_complex", "new_float", "new_flag", "warn_new_code"]
    z = joined["new_complex"]
    assert z.dtype == np.complex128 and z.mask.tolist() == [False, True, False]
    assert z.data.tolist() == [1 + 2j, 0j, 5 - 1j]
    assert joined["new_float"].mask.tolist() == [True, False, False]
    assert joined["new_float"].data.tolist() == [0.0, 3.5, 7.0]
    assert type(joined["new_flag"]) is np.ndarray and joined["new_flag"].tolist() == [1, 0, 1]
    assert joined["warn_new_code"].tolist() == [False, True, False]  # False where it was absent


def test_transfer_functions_on_the_library_and_on_the_clients(engine: Any) -> None:
    from drcore.examples import CONTROL_DERIVATIVES

    jet = drcore.examples()["jet-transport"]
    jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    w = np.array([0.1, 1.0, 10.0])
    got = engine.transfer_functions(jet, ["r", "phi"], ["rudder"], "full", w)
    assert got == drcore.transfer_functions(jet, ["r", "phi"], ["rudder"], "full", w.tolist())
    assert engine.transfer_functions(jet) == drcore.transfer_functions(jet)
    with pytest.raises(drcore.DrcoreError, match="Cl_da"):
        engine.transfer_functions(drcore.examples()["jet-transport"])
