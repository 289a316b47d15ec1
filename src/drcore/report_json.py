"""The contract's reports as JSON text, straight from the kernel's columns.

Building tens of Python dicts per aircraft and serializing them costs far more than the
numerics for a large batch (and holds all of them in memory at once). Here the numbers of a
block of aircraft become one float matrix, serialized in one call; each aircraft's JSON is then
a ``%`` template filled from that matrix's row. Rows the template does not describe (a method
that could not be evaluated, a missing eigenvector, a coupled roll-spiral pair) are written from
the dict reports of :mod:`drcore.reporting`, which remain the definition of the layout: the
tests hold this module's output equal to theirs, key for key.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drcore.kernel import APPROXIMATIONS, COMPONENT_FIELDS, ERROR_FIELDS, FLOAT_FIELDS, Solution
from drcore.modes import STATES, phase_degrees
from drcore.ratios import Ratios
from drcore.reporting import _reports, gc_paused, warning_entries

__all__ = ["BLOCK", "Dumps", "TextBlock", "report_blocks", "report_texts", "stdlib_dumps"]

BLOCK = 1000
"""Aircraft per serialized block: bounds the text held at once."""

try:
    from drcore import _splice
except ImportError:  # built without a compiler: the pure-Python path, the same bytes
    _splice = None  # type: ignore[assignment]

_SPLICE = None if _splice is None else _splice.splice
"""The C row writer (``drcore/_splice.c``; its signature in ``_splice.pyi``), or None for the
pure-Python one (tests set it to compare the two)."""

Dumps = Callable[[Any], bytes]


def stdlib_dumps(obj: Any) -> bytes:
    """JSON bytes by the standard library, NaN and infinity as null (the default ``dumps``)."""
    if isinstance(obj, np.ndarray):
        cells = obj.astype(object)
        cells[~np.isfinite(obj)] = None
        obj = cells.tolist()
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).encode()


class _Template:
    """Literal text with slots: floats (one matrix column each), ready-made JSON tokens, and
    booleans (one bool column each), which select among variants of the literal text."""

    def __init__(self) -> None:
        self.parts: list[str | int | None] = []  # text, the index of a bool slot, or a slot
        self.floats: list[NDArray[np.float64]] = []
        self.tokens: list[list[bytes]] = []
        self.bools: list[NDArray[np.bool_]] = []
        self.order: list[str] = []  # "f" or "t", slot by slot

    def lit(self, text: str) -> None:
        self.parts.append(text)

    def key(self, name: str, first: bool = False) -> None:
        self.lit(("" if first else ",") + json.dumps(name) + ":")

    def f(self, col: NDArray[Any]) -> None:
        self.parts.append(None)
        self.order.append("f")
        self.floats.append(col)

    def c(self, col: NDArray[Any]) -> None:
        self.lit('{"re":')
        self.f(col.real)
        self.lit(',"im":')
        self.f(col.imag)
        self.lit("}")

    def t(self, tokens: list[bytes]) -> None:
        self.parts.append(None)
        self.order.append("t")
        self.tokens.append(tokens)

    def b(self, col: NDArray[np.bool_]) -> None:
        self.parts.append(len(self.bools))
        self.bools.append(col)

    def floats_object(self, fields: Sequence[tuple[str, NDArray[Any]]]) -> None:
        self.lit("{")
        for i, (name, col) in enumerate(fields):
            self.key(name, first=i == 0)
            self.f(col)
        self.lit("}")

    def variant(self, code: int) -> tuple[bytes, ...]:
        """The literal pieces between the slots, bool slot ``i`` written as bit ``i`` of
        ``code``."""
        pieces: list[str] = []
        text: list[str] = []
        for p in self.parts:
            if p is None:
                pieces.append("".join(text))
                text = []
            elif isinstance(p, str):
                text.append(p)
            else:
                text.append("true" if code >> p & 1 else "false")
        pieces.append("".join(text))
        return tuple(piece.encode() for piece in pieces)

    def codes(self) -> NDArray[np.int64]:
        """Each row's bool slots as the bits of one integer."""
        code = np.zeros(self.bools[0].shape if self.bools else (0,), dtype=np.int64)
        for i, col in enumerate(self.bools):
            code |= col.astype(np.int64) << i
        return code


def _mode(t: _Template, m: str, cols: dict[str, NDArray[Any]], has_exact: bool) -> None:
    """A mode result, as ``reporting._mode_results`` lays out an evaluable one."""
    t.lit('{"evaluable":true')
    t.key("eigenvalue")
    t.c(cols["eigenvalue"])
    t.key("eigenvalue_per_s")
    t.c(cols["eigenvalue_per_s"])
    t.key("roots")
    t.lit("[")
    t.c(cols["eigenvalue"])
    t.lit(",")
    t.c(cols["other_root"])
    t.lit("]")
    t.key("oscillatory")
    t.b(cols["oscillatory"])
    for field in FLOAT_FIELDS:
        t.key(field)
        t.f(cols[field])
    vec = cols["eigenvector"]
    mag = np.abs(vec)
    phase = phase_degrees(vec)
    t.key("eigenvector")
    t.lit("{")
    for k, state in enumerate(STATES):
        t.key(state, first=k == 0)
        parts = [("re", vec[k].real), ("im", vec[k].imag), ("magnitude", mag[k])]
        t.floats_object([*parts, ("phase_deg", phase[k])])
    t.lit("}")
    t.key("phi_beta_ratio")
    t.f(cols["phi_beta_ratio"])
    t.key("within_validity")
    t.b(cols["within_validity"])
    if m in APPROXIMATIONS:
        t.key("error_vs_exact")
        if has_exact:
            names = ("eigenvalue", "damping_rate", "damped_frequency")
            t.floats_object([(n, cols[e]) for n, e in zip(names, ERROR_FIELDS, strict=True)])
        else:
            t.lit("null")
    if m == "improved":
        t.key("components")
        t.floats_object([(c, cols[c]) for c in COMPONENT_FIELDS])
    t.lit("}")


_NEUTRAL = '{"eigenvalues":[{"re":0.0,"im":0.0},{"re":0.0,"im":0.0}],"states":["xi","psi"]}'


def _other(t: _Template, sol: Solution) -> None:
    """Other modes, as ``reporting._other_mode_reports`` lays out a real roll and spiral."""
    om = sol.other_modes
    if om is None:
        t.lit("{}")
        return
    t.lit('{"source":' + json.dumps(sol.other_modes_source))
    for name in ("roll", "spiral"):
        t.key(name)
        t.lit('{"eigenvalue":{"re":')
        t.f(om[f"{name}_eigenvalue"])
        t.lit(',"im":0.0},"eigenvalue_per_s":{"re":')
        t.f(om[f"{name}_eigenvalue_per_s"])
        t.lit(',"im":0.0}')
        for k in ("time_constant_s", "time_to_half_s", "time_to_double_s"):
            t.key(k)
            t.f(om[f"{name}_{k}"])
        t.lit("}")
    t.lit(',"roll_spiral":null,"neutral":' + _NEUTRAL + "}")


def _template(
    sol: Solution, names: list[bytes], units: list[bytes], warnings: list[bytes]
) -> _Template:
    """A report, as ``reporting._reports`` lays it out."""
    t = _Template()
    t.lit('{"name":')
    t.t(names)
    t.key("units")
    t.t(units)
    t.key("ratios")
    t.floats_object(list(sol.ratios.as_named().items()))
    t.key("roll_damping_ratio")
    t.f(sol.ratios.lp)
    t.key("time_scale_s")
    t.f(sol.ratios.ts)
    t.key("methods")
    t.lit("{")
    for i, m in enumerate(sol.methods):
        t.key(m, first=i == 0)
        _mode(t, m, sol.methods[m], "exact" in sol.methods)
    t.lit("}")
    t.key("other_modes")
    _other(t, sol)
    t.key("warnings")
    t.t(warnings)
    t.lit("}")
    return t


def _irregular(sol: Solution) -> NDArray[np.bool_]:
    """Rows the template does not describe."""
    odd = np.zeros(sol.n, dtype=bool)
    for cols in sol.methods.values():
        odd |= ~cols["evaluable"]
        odd |= ~np.isfinite(cols["eigenvector"]).all(axis=0)
        if "error_eigenvalue" in cols:
            odd |= ~np.isfinite(cols["error_eigenvalue"])
    if sol.other_modes is not None:
        odd |= ~(sol.other_modes["ok"] & ~sol.other_modes["coupled"])
    return odd


def _rows(sol: Solution, idx: NDArray[np.intp]) -> Solution:
    def take(cols: dict[str, NDArray[Any]]) -> dict[str, NDArray[Any]]:
        return {k: v[..., idx] for k, v in cols.items()}

    return Solution(
        n=int(idx.size),
        ratios=Ratios(*(getattr(sol.ratios, f)[idx] for f in Ratios.__slots__)),
        methods={m: take(c) for m, c in sol.methods.items()},
        other_modes=None if sol.other_modes is None else take(sol.other_modes),
        other_modes_source=sol.other_modes_source,
        warnings={code: {m: w[idx] for m, w in pm.items()} for code, pm in sol.warnings.items()},
    )


def _warning_tokens(sol: Solution) -> list[bytes]:
    # Messages are plain ASCII without quotes or backslashes (a test holds them to it), so they
    # go into JSON strings as they are.
    methods_json: dict[tuple[str, ...], str] = {}

    def one(code: str, message: str, methods: tuple[str, ...]) -> str:
        ms = methods_json.get(methods)
        if ms is None:
            ms = methods_json[methods] = json.dumps(list(methods), separators=(",", ":"))
        return f'{{"code":"{code}","message":"{message}","methods":{ms}}}'

    return [
        ("[" + ",".join([one(*w) for w in row]) + "]").encode() if row else b"[]"
        for row in warning_entries(sol)
    ]


@dataclass(frozen=True, slots=True)
class TextBlock:
    """Rows ``start`` to ``stop`` of a solution, ready to be written as JSON text."""

    start: int
    stop: int
    _write: Callable[[bytes | None], list[bytes] | bytes]

    def texts(self) -> list[bytes]:
        """Each row's report as its own JSON text."""
        out = self._write(None)
        assert isinstance(out, list)
        return out

    def joined(self, sep: bytes) -> bytes:
        """The rows' texts joined by ``sep``: one bytes, written in one pass."""
        out = self._write(sep)
        assert isinstance(out, bytes)
        return out


def report_texts(
    sol: Solution,
    names: Sequence[str | None],
    units: Sequence[str],
    dumps: Dumps = stdlib_dumps,
) -> Iterator[list[bytes]]:
    """The JSON text (UTF-8 bytes) of each row's report, in blocks of :data:`BLOCK` rows.

    ``json.loads`` of each text equals the dict of :func:`drcore.reporting.reports` for that
    row. Bytes throughout: the text is bound for a socket. ``dumps`` serializes a C-contiguous
    float matrix (NaN and infinity as null) and a dict; ``orjson.dumps`` with
    ``OPT_SERIALIZE_NUMPY`` is the fast choice, the default is the standard library's.
    """
    for block in report_blocks(sol, names, units, dumps):
        yield block.texts()


def report_blocks(
    sol: Solution,
    names: Sequence[str | None],
    units: Sequence[str],
    dumps: Dumps = stdlib_dumps,
) -> Iterator[TextBlock]:
    """As :func:`report_texts`, a :class:`TextBlock` per block: its texts are written when
    asked for, as a list or joined (the joined form saves a copy of a large answer)."""
    with gc_paused():
        n = sol.n
        name_tokens = [dumps(x) if x is not None else b"null" for x in names]
        unit_json = {u: dumps(u) for u in set(units)}
        unit_tokens = [unit_json[u] for u in units]
        t = _template(sol, name_tokens, unit_tokens, _warning_tokens(sol))
        # The floats, in order, lie between the first two tokens and the last: a row's text is
        # its template's pieces around (name, units, *floats, warnings), with no reordering.
        if t.order != ["t", "t", *["f"] * len(t.floats), "t"]:
            raise AssertionError("report template: tokens are not name, units, ..., warnings")
        k = len(t.floats)
        codes, choice_arr = np.unique(t.codes(), return_inverse=True)
        templates = [t.variant(int(code)) for code in codes]
        choice: list[int] = choice_arr.tolist()
        special: dict[int, bytes] = {}
        odd = _irregular(sol)
        if odd.any():
            idx = np.flatnonzero(odd).tolist()
            sub = _reports(
                _rows(sol, np.asarray(idx)), [names[i] for i in idx], [units[i] for i in idx]
            )
            special = {i: dumps(rep) for i, rep in zip(idx, sub, strict=True)}
        names_b, units_b, warnings_b = t.tokens
        splice = _SPLICE
        formats = [b"%s".join(p.replace(b"%", b"%%") for p in tmpl) for tmpl in templates]

    def writer(a: int, b: int) -> Callable[[bytes | None], list[bytes] | bytes]:
        def write(sep: bytes | None) -> list[bytes] | bytes:
            with gc_paused():
                block = np.empty((b - a, k))
                for j, col in enumerate(t.floats):
                    block[:, j] = col[a:b]
                numbers = dumps(block)
                before, after = (names_b[a:b], units_b[a:b]), (warnings_b[a:b],)
                mine = [i - a for i in special if a <= i < b]
                if splice is not None and sep is not None and not mine:
                    return splice(numbers, templates, choice[a:b], before, after, sep)
                if splice is not None:
                    out = splice(numbers, templates, choice[a:b], before, after)
                else:
                    out = [
                        formats[c] % (name, unit, *row.split(b","), warn)
                        for row, c, name, unit, warn in zip(
                            numbers[2:-2].split(b"],["),
                            choice[a:b],
                            *before,
                            *after,
                            strict=True,
                        )
                    ]
                for i in mine:
                    out[i] = special[a + i]
                return out if sep is None else sep.join(out)

        return write

    for a in range(0, n, BLOCK):
        b = min(n, a + BLOCK)
        yield TextBlock(a, b, writer(a, b))
