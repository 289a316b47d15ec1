"""No internals of dependencies (issue 10): nothing in ``service/`` or ``src/`` imports or reads a
name starting with ``_`` from fastapi, starlette, uvicorn, pydantic or prometheus_client, nor
uses uvicorn's worker supervisor, its startup-failure constant, or prometheus_client's value
class. Checked on the sources' syntax trees, so a string or a comment does not count.

Nor does anything there import one of uvicorn's protocol modules (``uvicorn.protocols...``,
which uvicorn does not document: the server is chosen by ``Config(http=..., loop=...)``) or
name one in a string (``http="uvicorn.protocols.http.h11_impl:H11Protocol"`` or a subclass of
it), issue 20: ``service/protocol.py`` subclassed ``H11Protocol`` and drove attributes of it.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("fastapi", "starlette", "uvicorn", "pydantic", "pydantic_core", "prometheus_client")
FORBIDDEN_NAMES = frozenset(("ValueClass", "Multiprocess", "STARTUP_FAILURE"))
# uvicorn's protocol implementations, by module or in a string that names one.
PROTOCOL_MODULES = re.compile(r"uvicorn\.protocols|h11_impl|httptools_impl")

# Files whose owner removes their internals in another branch: each entry is skipped until that
# branch is merged, when this set is to be emptied.
ALLOWED_FOR_NOW: frozenset[str] = frozenset()

SOURCES = sorted(
    path
    for folder in ("service", "src")
    for path in (ROOT / folder).rglob("*.py")
    if path.relative_to(ROOT).as_posix() not in ALLOWED_FOR_NOW
)


def _is_dependency(module: str | None) -> bool:
    return module is not None and module.split(".")[0] in PACKAGES


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _internal_module(module: str) -> bool:
    private = any(_private(part) for part in module.split("."))
    return private or PROTOCOL_MODULES.search(module) is not None


def violations(source: str) -> list[str]:
    """What in ``source`` reaches into a dependency's internals."""
    tree = ast.parse(source)
    found: list[str] = []
    aliases: set[str] = set()  # local names bound to a dependency's module or object
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if _is_dependency(alias.name):
                    if _internal_module(alias.name):
                        found.append(f"line {node.lineno}: import {alias.name}")
                    aliases.add((alias.asname or alias.name).split(".")[0])
        elif isinstance(node, ast.ImportFrom) and _is_dependency(node.module):
            assert node.module is not None
            if _internal_module(node.module):
                found.append(f"line {node.lineno}: from {node.module}")
            for alias in node.names:
                if PROTOCOL_MODULES.search(f"{node.module}.{alias.name}"):
                    found.append(f"line {node.lineno}: from {node.module} import {alias.name}")
                    continue
                if _private(alias.name) or alias.name in FORBIDDEN_NAMES:
                    found.append(f"line {node.lineno}: from {node.module} import {alias.name}")
                aliases.add(alias.asname or alias.name)
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            base = node.value
            while isinstance(base, ast.Attribute):
                base = base.value
            from_dependency = isinstance(base, ast.Name) and base.id in aliases
            internal = _private(node.attr) or node.attr in FORBIDDEN_NAMES
            if from_dependency and (internal or PROTOCOL_MODULES.search(ast.unparse(node))):
                found.append(f"line {node.lineno}: .{node.attr}")
        elif isinstance(node, ast.Name) and node.id in FORBIDDEN_NAMES:
            found.append(f"line {node.lineno}: {node.id}")
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and PROTOCOL_MODULES.search(node.value)
        ):
            found.append(f"line {node.lineno}: {node.value!r}")
    return found


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_internals_of_dependencies(path: Path) -> None:
    assert violations(path.read_text()) == []


@pytest.mark.parametrize(
    "source",
    [
        "from fastapi.routing import _effective_route_context_var",
        "from uvicorn.main import STARTUP_FAILURE",
        "from uvicorn.supervisors.multiprocess import Multiprocess",
        "import prometheus_client.values\nprometheus_client.values.ValueClass",
        "from prometheus_client import values\nvalues.ValueClass",
        "import h11\nfrom uvicorn.protocols.http import h11_impl\nh11_impl._x",
        "from starlette._utils import collapse_excgroups",
        "import pydantic\npydantic._internal",
        # The old subclass of service/protocol.py, and the ways around an import check.
        "from uvicorn.protocols.http.h11_impl import H11Protocol\nclass P(H11Protocol): pass",
        "import uvicorn.protocols.http.httptools_impl",
        "from uvicorn.protocols.http import h11_impl",
        "from uvicorn.protocols import utils",
        "import uvicorn\nuvicorn.protocols.http",
        'uvicorn.Config(app, http="uvicorn.protocols.http.h11_impl:H11Protocol")',
        'HTTP = "service.protocol:GuardedH11Protocol"\nPROTOCOL = "h11_impl"',
    ],
)
def test_the_scan_finds_internals(source: str) -> None:
    assert violations(source)


def test_the_scan_allows_public_names_and_own_privates() -> None:
    source = (
        "import uvicorn\nuvicorn.Server\n"
        'uvicorn.Config("service.main:app", http="httptools", loop="uvloop", ws="none")\n'
        "class P:\n"
        "    def f(self):\n"
        "        return self.conn, self._limits, self.__class__\n"
    )
    assert violations(source) == []


def test_no_module_of_the_service_is_a_server_protocol() -> None:
    # The server's protocol is uvicorn's own, chosen by name: no module of ours takes its place.
    assert not (ROOT / "service" / "protocol.py").exists()
    for path in SOURCES:
        tree = ast.parse(path.read_text())
        bases = [
            base.id if isinstance(base, ast.Name) else getattr(base, "attr", "")
            for cls in ast.walk(tree)
            if isinstance(cls, ast.ClassDef)
            for base in cls.bases
        ]
        assert not [b for b in bases if b.endswith("Protocol") and b != "Protocol"], path
