"""No internals of dependencies (issue 10): nothing in ``service/`` or ``src/`` imports or reads a
name starting with ``_`` from fastapi, starlette, uvicorn, pydantic or prometheus_client, nor
uses uvicorn's worker supervisor, its startup-failure constant, or prometheus_client's value
class. Checked on the sources' syntax trees, so a string or a comment does not count.

uvicorn's ``http=`` hook is used (``service.protocol`` subclasses ``H11Protocol``) only through
:class:`asyncio.Protocol`'s documented callbacks: the subclass overrides nothing else, calls
uvicorn's own, and reads or sets no attribute of uvicorn's (checked below).
"""

from __future__ import annotations

import ast
import asyncio
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("fastapi", "starlette", "uvicorn", "pydantic", "pydantic_core", "prometheus_client")
FORBIDDEN_NAMES = frozenset(("ValueClass", "Multiprocess", "STARTUP_FAILURE"))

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


def violations(source: str) -> list[str]:
    """What in ``source`` reaches into a dependency's internals."""
    tree = ast.parse(source)
    found: list[str] = []
    aliases: set[str] = set()  # local names bound to a dependency's module or object
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if _is_dependency(alias.name):
                    if any(_private(part) for part in alias.name.split(".")):
                        found.append(f"line {node.lineno}: import {alias.name}")
                    aliases.add((alias.asname or alias.name).split(".")[0])
        elif isinstance(node, ast.ImportFrom) and _is_dependency(node.module):
            assert node.module is not None
            if any(_private(part) for part in node.module.split(".")):
                found.append(f"line {node.lineno}: from {node.module}")
            for alias in node.names:
                if _private(alias.name) or alias.name in FORBIDDEN_NAMES:
                    found.append(f"line {node.lineno}: from {node.module} import {alias.name}")
                aliases.add(alias.asname or alias.name)
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            base = node.value
            while isinstance(base, ast.Attribute):
                base = base.value
            from_dependency = isinstance(base, ast.Name) and base.id in aliases
            if from_dependency and (_private(node.attr) or node.attr in FORBIDDEN_NAMES):
                found.append(f"line {node.lineno}: .{node.attr}")
        elif isinstance(node, ast.Name) and node.id in FORBIDDEN_NAMES:
            found.append(f"line {node.lineno}: {node.id}")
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
    ],
)
def test_the_scan_finds_internals(source: str) -> None:
    assert violations(source)


def test_the_scan_allows_public_names_and_own_privates() -> None:
    source = (
        "from uvicorn.protocols.http.h11_impl import H11Protocol\n"
        "import uvicorn\nuvicorn.Server\n"
        "class P(H11Protocol):\n"
        "    def f(self):\n"
        "        return self.conn, self._limits, self.__class__\n"
    )
    assert violations(source) == []


# The callbacks asyncio documents for a streaming protocol: the only methods a subclass of a
# server's protocol may override, and nothing of the instance but its own state is touched.
PROTOCOL_CALLBACKS = frozenset(
    name
    for base in (asyncio.BaseProtocol, asyncio.Protocol)
    for name in vars(base)
    if not name.startswith("_")
)


def protocol_overreach(source: str, own: frozenset[str] = frozenset({"drcore_guard"})) -> list[str]:
    """What a subclass of a uvicorn protocol in ``source`` does beyond asyncio's callbacks."""
    found = []
    for cls in (n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.ClassDef)):
        if not any(isinstance(b, ast.Name) and b.id.endswith("Protocol") for b in cls.bases):
            continue
        for node in cls.body:
            if isinstance(node, ast.FunctionDef) and node.name not in PROTOCOL_CALLBACKS:
                found.append(f"line {node.lineno}: overrides {node.name}")
        for node in ast.walk(cls):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id == "self"
                and node.attr not in own
            ):
                found.append(f"line {node.lineno}: self.{node.attr}")
    return found


def test_the_protocol_subclass_uses_only_asyncios_callbacks() -> None:
    assert protocol_overreach((ROOT / "service" / "protocol.py").read_text()) == []


@pytest.mark.parametrize(
    "source",
    [
        "class P(H11Protocol):\n    def send_400_response(self, msg):\n        pass\n",
        "class P(H11Protocol):\n    def data_received(self, d):\n        self.cycle = None\n",
        "class P(H11Protocol):\n    def eof_received(self):\n        return self.flow\n",
    ],
)
def test_the_protocol_check_finds_overreach(source: str) -> None:
    assert protocol_overreach(source)
