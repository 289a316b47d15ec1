"""drcore.client against the real server and in process (httpx.ASGITransport): the library's
answers, batches split and joined, retries, several base URLs and their cool-downs, problems as
ProblemError, no answer as TransportError, progress bars, the pictures; every public function
of drcore has its twin of the same signature and the same answer on the paper's examples."""

from __future__ import annotations

import asyncio
import inspect
import subprocess
import sys
from collections.abc import Awaitable, Callable, Iterator
from typing import Any, ClassVar

import httpx
import numpy as np
import pytest

import drcore
import drcore.client
from drcore.client import AsyncClient, Client, ProblemError, TransportError
from drcore.examples import CONTROL_DERIVATIVES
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
        expected = TransportError if kind == "connect" else ProblemError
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


def test_requirements_on_the_library_and_on_the_client(engine: Any, jet: dict[str, Any]) -> None:
    """The Level boundaries: the library's answer, number for number; a bad input name is a
    ValueError naming the field."""
    hq = {"class": "III", "category": "B"}
    want = drcore.requirements(jet, hq, ["Cn_rbar", "izz"])
    assert engine.requirements(jet, hq, ["Cn_rbar", "izz"]) == want
    own = engine.requirements({**jet, "handling_qualities": hq}, None, "Cn_rbar")
    assert own["methods"] == drcore.requirements(jet, hq, ["Cn_rbar"])["methods"]
    with pytest.raises(ValueError, match="parameters"):
        engine.requirements(jet, hq, ["Cn_rbarr"])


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


# --- every public function of drcore has its twin on both clients: same signature, same answer


CLIENT_ONLY = {"progress": "a tqdm bar over the requests a call is split into"}
"""Keyword-only parameters a twin may add after the library's, with a default."""
EXEMPT = {
    "warmup": "compiles the in-process kernel; a server warms its own at start (/readyz)",
}
"""Public functions without a twin, and why. Constants and classes need none."""
HQ = {"class": "IV", "category": "B"}
HQ_III_B = {"class": "III", "category": "B"}


def _public_functions() -> list[str]:
    return [n for n in drcore.__all__ if inspect.isfunction(getattr(drcore, n))]


def _shape(p: inspect.Parameter) -> tuple[Any, ...]:
    return (p.name, p.kind, p.default, p.annotation)


def test_every_public_function_has_its_twin_with_the_same_signature() -> None:
    for name in drcore.__all__:
        obj = getattr(drcore, name)
        if not inspect.isfunction(obj):  # a constant or a class
            assert inspect.isclass(obj) or not callable(obj), name
    assert set(EXEMPT) <= set(_public_functions()), "an exemption of no public function"
    for name in (n for n in _public_functions() if n not in EXEMPT):
        want = [_shape(p) for p in inspect.signature(getattr(drcore, name)).parameters.values()]
        for cls in (Client, AsyncClient):
            twin = getattr(cls, name, None)
            assert twin is not None, f"drcore.{name} has no twin {cls.__name__}.{name}"
            assert inspect.iscoroutinefunction(twin) is (cls is AsyncClient), (cls, name)
            got = list(inspect.signature(twin).parameters.values())[1:]  # self
            extra = [p for p in got if p.name in CLIENT_ONLY]
            assert all(p.kind is p.KEYWORD_ONLY and p.default is False for p in extra), name
            assert [_shape(p) for p in got if p.name not in CLIENT_ONLY] == want, (cls, name)


def _jet_columns(n: int = 9) -> dict[str, Any]:
    """The paper's two aircraft, alternating, with C_l,pbar through the improved form's 0."""
    rows = [drcore.examples()[k] for k in ("jet-transport", "light-airplane")] * n
    rows = rows[:n]
    cols: dict[str, Any] = {
        k: np.array([float(r[k]) for r in rows])
        for k in ("wing_area", "span", "weight", "ixx", "izz", "airspeed")
    }
    cols["density"] = np.array([float(r.get("density") or 0.0) for r in rows])
    cols |= {d: np.array([r["derivatives"][d] for r in rows]) for d in rows[0]["derivatives"]}
    cols["Cl_pbar"][n // 2] = 0.0
    return cols


def _calls() -> dict[str, list[tuple[tuple[Any, ...], dict[str, Any]]]]:
    """Each twin's calls on the paper's examples: every argument of the library's at least
    once beside its default."""
    ex = drcore.examples()
    jet, light = ex["jet-transport"], ex["light-airplane"]
    cols = _jet_columns()
    bad = {**jet, "span": -1.0}
    jet_c = {**jet, "derivatives": jet["derivatives"] | CONTROL_DERIVATIVES["jet-transport"]}
    # Twelve jets whose rudder power falls from the paper's to a tenth (the last few cannot
    # reach a damping ratio of 0.3 in [0.1, 2] s), in two units' rows for the second call.
    fleet: dict[str, Any] = {k: np.full(12, float(v)) for k, v in jet.items()
                             if k not in ("name", "units", "derivatives")}  # fmt: skip
    fleet |= {k: np.full(12, float(v)) for k, v in jet_c["derivatives"].items()}
    fleet["Cn_dr"] = np.linspace(-0.1, -0.01, 12)
    units = np.where(np.arange(12) % 4 == 1, "si", "imperial")
    broken = fleet | {"span": np.where(np.arange(12) == 7, -1.0, fleet["span"]),
                      "Cn_dr": np.where(np.arange(12) == 3, 0.0, fleet["Cn_dr"])}  # fmt: skip
    no_rudder: dict[str, Any] = broken | {
        k: [*fleet[k][:4].tolist(), *[None] * 8] for k in ("CY_dr", "Cl_dr", "Cn_dr")
    }
    return {
        "evaluate": [
            ((jet,), {}),
            ((drcore.Aircraft.from_dict(light), ["full", "exact"]), {"handling_qualities": HQ}),
        ],
        "evaluate_batch": [
            (([jet, light] * 6,), {}),
            (([jet, light, jet], "improved"), {"handling_qualities": HQ, "fields": ["eigenvalue"]}),
            (([light, bad, jet] * 4,), {"errors": "collect"}),
        ],
        "evaluate_batch_blocks": [
            (([jet, light] * 6,), {"block": 5}),
            (([bad, light],), {"errors": "collect", "fields": ["damping_ratio"], "block": 1}),
        ],
        "evaluate_columns": [
            ((cols,), {}),
            (
                (cols, "imperial", ["exact", "improved"]),
                {"jacobian": ["Cn_beta", "ixx"], "handling_qualities": HQ},
            ),
            (
                (cols, "imperial", ["exact", "improved"]),
                {"jacobian": ["Cn_beta", "ixx"], "fields": ["d_damping_ratio_d_ixx", "R_Ds"]},
            ),
            (
                (cols, np.where(np.arange(9) % 2 == 0, "imperial", "si"), "exact"),
                {"masked": False, "fields": ["eigenvalue", "damping_ratio", "oscillatory"]},
            ),
            (
                (cols | {"span": np.where(np.arange(9) == 7, -1.0, cols["span"])},),
                {"errors": "collect", "masked": False, "complex_parts": True, "nulls": False},
            ),
        ],
        "sweep": [
            ((jet, "Cl_pbar", np.linspace(-0.9, 0.05, 12)), {}),
            (
                (light, "ixx", [900.0, 1100.0], ["exact", "full"]),
                {"handling_qualities": HQ, "fields": ["damping_ratio"]},
            ),
        ],
        "sensitivity": [
            ((jet,), {}),
            ((light, ["Cn_beta", "ixx", "airspeed"], "improved"), {}),
            ((cols,), {"units": "imperial"}),
            ((cols, ["Cl_pbar"], ["exact"]), {"units": "imperial"}),
        ],
        "mode_shape": [((jet,), {}), ((light, "improved"), {}), ((jet, "full"), {})],
        "response": [
            ((jet,), {}),
            ((light, {"p_deg_s": 2.0, "phi_deg": -1.0}, 3.0, 7, "full"), {}),
            ((jet_c, {}, 5.0, 11, "exact", {"control": "rudder", "shape": "doublet"}), {}),
        ],
        "transfer_functions": [
            ((jet_c,), {}),
            ((jet_c, ["r", "phi"], ["rudder"], "full", np.array([0.1, 1.0, 10.0])), {}),
        ],
        "transfer_functions_columns": [
            ((fleet,), {}),
            ((fleet, units, ["r", "beta"], None, "full"), {}),
            ((broken, "imperial"), {"errors": "collect"}),
            # Rows 4 .. 11 without a rudder: whole requests of them (of 4 rows) lack it.
            ((no_rudder, "imperial", None, ["rudder", "aileron"]), {"errors": "collect"}),
        ],
        "examples": [((), {})],
        "uncertainty": [
            (
                (jet, {"class": "III", "category": "B"}, {"Cn_rbar": {"sd_rel": 0.3}}),
                {"samples": 2000, "seed": 1},
            ),
            (
                (
                    light,
                    HQ,
                    {"Cn_beta": {"low": 0.05, "high": 0.1}, "ixx": {"sd_rel": 0.1}},
                    500,
                    7,
                ),
                {
                    "correlation": [[1.0, 0.4], [0.4, 1.0]],
                    "methods": "exact",
                    "modes": ["dutch_roll", "roll"],
                },
            ),
            # A fleet of designs (POST .../uncertainty/columns), split in requests; one with a
            # unit per row (requests of one unit each, their designs scattered back).
            (
                (cols, HQ, {"Cn_rbar": {"sd_rel": 0.3}, "ixx": {"sd_rel": 0.5}}, 300, 4),
                {"units": "imperial"},
            ),
            (
                (cols, HQ_III_B, {"Cn_beta": {"half_width_rel": 0.2}}, 200, 9),
                {
                    "units": np.where(np.arange(9) % 2 == 0, "imperial", "si"),
                    "methods": ["improved"],
                    "correlation": {},
                },
            ),
        ],
        "yaw_damper": [
            ((jet_c,), {"gain": 0.05}),
            (
                (jet_c, None, {"level": 1}, 2.0),
                {"handling_qualities": {"class": "III", "category": "B"}, "locus_points": 11},
            ),
        ],
        "yaw_damper_columns": [
            ((fleet, "imperial", None, {"level": 1}, 2.0), {"handling_qualities": HQ_III_B}),
            ((fleet, units, np.linspace(0.0, 6.0, 12)), {"model": "full"}),
            (
                (fleet, "imperial", None, {"damping_ratio": 0.3}),
                {
                    "washout_s": np.where(np.arange(12) % 3 == 0, np.nan, 2.0),
                    "gain_range": [0.1, 2.0],
                    "locus_points": 9,
                    "errors": "collect",
                },
            ),
            ((broken, "imperial", 0.5), {"errors": "collect"}),
        ],
        "requirements": [
            ((jet, {"class": "III", "category": "B"}, ["Cn_rbar", "izz"]), {}),
            ((light, HQ, "Cn_beta", ["traditional"]), {}),
        ],
    }


def assert_same(got: Any, want: Any, where: str = "") -> None:
    """The library's answer, exactly: the same dicts (keys in order), lists, arrays (type,
    dtype, mask, values bit for bit, NaN where NaN) and, for a collected error, a DrcoreError
    at the same index."""
    if isinstance(want, drcore.InputError):
        assert isinstance(got, drcore.DrcoreError) and got.index == want.index, where
        assert want.param in str(got), where
    elif isinstance(want, dict):
        assert isinstance(got, dict) and list(got) == list(want), (where, list(got), list(want))
        for key in want:
            assert_same(got[key], want[key], f"{where}.{key}")
    elif isinstance(want, list | tuple):
        assert type(got) is type(want) and len(got) == len(want), where
        for i, (a, b) in enumerate(zip(got, want, strict=True)):
            assert_same(a, b, f"{where}[{i}]")
    elif isinstance(want, np.ndarray):
        assert type(got) is type(want) and got.dtype == want.dtype, (where, type(got), got.dtype)
        assert np.array_equal(np.ma.getmaskarray(got), np.ma.getmaskarray(want)), where
        assert np.array_equal(np.ma.getdata(got), np.ma.getdata(want), equal_nan=True), where
    else:
        assert type(got) is type(want) and got == want, (where, got, want)


def _answer(fn: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    out = fn(*args, **kwargs)
    return list(out) if isinstance(out, Iterator) else out


def test_every_twin_is_called_here() -> None:
    assert set(_calls()) == set(_public_functions()) - set(EXEMPT)


@pytest.mark.parametrize("name", sorted(set(_public_functions()) - set(EXEMPT)))
def test_each_twin_answers_as_the_library(name: str, live: LiveServer) -> None:
    """On the real server (Client, its batches split in requests of 5) and in process
    (AsyncClient over ASGI, of 4): the library's answer."""
    with Client(live.base, max_batch_items=5) as client:
        for args, kwargs in _calls()[name]:
            want = _answer(getattr(drcore, name), args, kwargs)
            assert_same(_answer(getattr(client, name), args, kwargs), want, name)
            got = _Blocking(max_batch_items=4).__getattr__(name)(*args, **kwargs)
            assert_same(list(got) if isinstance(got, Iterator) else got, want, name)


class _Refusing(httpx.AsyncBaseTransport):
    """Refuses every connection to the hosts in ``down``; passes the others on."""

    def __init__(self, inner: httpx.AsyncBaseTransport, down: set[str]) -> None:
        self.inner, self.down = inner, down
        self.hosts: list[str] = []

    async def handle_async_request(self, request: httpx.Request) -> httpx.Response:
        self.hosts.append(request.url.host)
        if request.url.host in self.down:
            raise httpx.ConnectError("Connection refused", request=request)
        return await self.inner.handle_async_request(request)


@pytest.mark.anyio
async def test_no_answer_is_a_transport_error() -> None:
    transport = _Refusing(_asgi(), {"a", "b"})
    async with AsyncClient(["http://a", "http://b"], transport=transport, retries=2,
                           backoff=0.0) as client:  # fmt: skip
        with pytest.raises(TransportError) as raised:
            await client.evaluate(drcore.examples()["jet-transport"])
    error = raised.value
    assert isinstance(error, drcore.DrcoreError) and isinstance(error, ConnectionError)
    assert isinstance(error.__cause__, httpx.ConnectError) and error.cause is error.__cause__
    assert "after 3 tries" in str(error) and error.url.endswith("/v1/dutch-roll")
    assert transport.hosts == ["a", "b", "a"]  # each try at the next (all cooling: in turn)

    def unsupported(request: httpx.Request) -> httpx.Response:
        raise httpx.UnsupportedProtocol("no such scheme")

    sync = Client("http://127.0.0.1:9", retries=2, transport=httpx.MockTransport(unsupported))
    with sync, pytest.raises(TransportError, match="after 1 tries: UnsupportedProtocol"):
        sync.evaluate(drcore.examples()["jet-transport"])  # not retried: it cannot pass
    with pytest.raises(drcore.InputError, match="base_url"):
        Client("drcore.internal:8000")


@pytest.mark.anyio
async def test_a_replica_that_refused_is_passed_over_for_its_cooldown(
    jet: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    transport = _Refusing(_asgi(), {"a"})
    urls = ["http://a", "http://b", "http://c"]
    async with AsyncClient(urls, transport=transport, backoff=0.0, cooldown=30) as client:
        for _ in range(6):  # the calls start at a, b, c, a, b, c in turn
            assert await client.evaluate(jet) == drcore.evaluate(jet)
        # a refused once, then was passed over: its turns went to the next, b.
        assert transport.hosts == ["a", "b", "b", "c", "b", "b", "c"]
        rows = [jet] * 12
        transport.hosts.clear()
        client.max_batch_items = 3
        assert await client.evaluate_batch(rows) == drcore.evaluate_batch(rows)
        assert "a" not in transport.hosts and len(transport.hosts) == 4
        later = drcore.client._clock() + 31  # the cool-down over: a is tried again, in its turn
        monkeypatch.setattr(drcore.client, "_clock", lambda: later)
        transport.hosts.clear()
        for _ in range(3):
            await client.evaluate(jet)
        assert transport.hosts.count("a") == 1
    # cooldown=0: a refused replica is tried in its turn every time.
    transport = _Refusing(_asgi(), {"a"})
    async with AsyncClient(urls[:2], transport=transport, backoff=0.0, cooldown=0) as client:
        for _ in range(4):
            await client.evaluate(jet)
    assert transport.hosts == ["a", "b", "b", "a", "b", "b"]


@pytest.mark.parametrize("form", ["rows", "columns"])
def test_a_split_batchs_problem_names_its_place_in_the_whole_batch(
    form: str, jet: dict[str, Any]
) -> None:
    """The 12th aircraft (index 11) in the third request of four: its index, its loc and its
    message name 11, as the library's InputError does, not the request's own 3."""
    rows = [jet] * 11 + [{**jet, "span": -1.0}] + [jet] * 3
    columns = _columns(15) | {"span": np.where(np.arange(15) == 11, -1.0, 120.0)}

    def call(engine: Any) -> None:
        if form == "rows":
            engine.evaluate_batch(rows)
        else:
            engine.evaluate_columns(columns, "imperial")

    with pytest.raises(drcore.InputError) as library:
        call(drcore)
    want = library.value
    assert want.index == 11
    for engine in (_Blocking(max_batch_items=4),):
        with pytest.raises(ProblemError) as raised:
            call(engine)
        problem = raised.value
        assert problem.index == 11
        loc = (
            ["body", "aircraft", 11, "span"] if form == "rows" else ["body", "columns", "span", 11]
        )
        assert [e["loc"] for e in problem.errors] == [loc]
        if form == "columns":  # drcore's words (a row's schema problem is pydantic's)
            assert problem.errors[0]["msg"] == str(want) and problem.detail == str(want)
        assert "index 3 " not in str(problem.problem)


class _FakeBar:
    """tqdm's interface as the client uses it."""

    made: ClassVar[list[_FakeBar]] = []

    def __init__(self, total: int, unit: str, desc: str) -> None:
        self.total, self.unit, self.n, self.closed = total, unit, 0, False
        _FakeBar.made.append(self)

    def update(self, k: int) -> None:
        self.n += k

    def close(self) -> None:
        self.closed = True


def test_a_split_call_shows_its_progress(
    monkeypatch: pytest.MonkeyPatch, live: LiveServer, jet: Any
) -> None:
    fake = type(sys)("tqdm")
    fake.tqdm = _FakeBar  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "tqdm", fake)
    columns = _columns(23)
    with Client(live.base, max_batch_items=5) as client:
        got = client.evaluate_columns(columns, "imperial", progress=True)
        assert_same_columns(got, drcore.evaluate_columns(columns, "imperial"))
        client.evaluate_batch([jet] * 7, progress=True)
    assert [(b.total, b.n, b.unit, b.closed) for b in _FakeBar.made] == [
        (23, 23, "aircraft", True),
        (7, 7, "aircraft", True),
    ]
    _FakeBar.made.clear()
    assert _Blocking(max_batch_items=4).sensitivity(columns, units="imperial", progress=True)
    assert [(b.total, b.n) for b in _FakeBar.made] == [(23, 23)]
    monkeypatch.setitem(sys.modules, "tqdm", None)  # not installed
    with Client(live.base) as client, pytest.raises(ImportError, match="pip install tqdm"):
        client.evaluate_batch([jet], progress=True)


def test_the_pictures_are_svg_text(live: LiveServer, jet: dict[str, Any]) -> None:
    """sweep_svg, mode_shape_svg, response_svg: the service's drawing of the library's
    answer, as text, on the real server and in process; request() on a negotiated picture
    gives its text too (it raised JSONDecodeError)."""
    from drcore.charts import condition
    from service.pictures import bode_chart, phasor_chart, response_chart
    from service.svg import sweep_chart

    light = drcore.examples()["light-airplane"]
    jet_c = {**jet, "derivatives": jet["derivatives"] | CONTROL_DERIVATIVES["jet-transport"]}
    values = [-0.6, -0.4, -0.2]
    want = {
        "sweep_svg": sweep_chart(
            drcore.sweep(jet, "Cl_pbar", values, ["exact"]),
            "imperial",
            condition=condition(jet, ["Cl_pbar"]),
        ),
        "mode_shape_svg": phasor_chart(
            drcore.mode_shape(light, "improved"), light["name"], condition(light)
        ),
        "response_svg": response_chart(
            drcore.response(jet, None, 5.0, 51), jet["name"], condition(jet)
        ),
        "transfer_functions_svg": bode_chart(
            drcore.transfer_functions(jet_c, ["r"], ["rudder"]), jet_c["name"]
        ),
    }
    calls = {
        "sweep_svg": ((jet, "Cl_pbar", values, ["exact"]), {}),
        "mode_shape_svg": ((light, "improved"), {}),
        "response_svg": ((jet,), {"duration_s": 5.0, "num": 51}),
        "transfer_functions_svg": ((jet_c, ["r"], ["rudder"]), {}),
    }
    with Client(live.base) as client:
        for name, (args, kwargs) in calls.items():
            for engine in (client, _Blocking()):
                text = getattr(engine, name)(*args, **kwargs)
                assert isinstance(text, str) and text == want[name], name
        negotiated = client.request("/v1/dutch-roll/mode-shape?format=svg", light)
        assert negotiated == phasor_chart(drcore.mode_shape(light), light["name"], condition(light))
        with pytest.raises(ProblemError) as raised:
            client.mode_shape_svg({**jet, "span": -1.0})
        assert raised.value.status == 422
