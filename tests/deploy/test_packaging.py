"""The package's declaration in pyproject.toml: every importable directory of drcore and the
service is a listed package (a wheel leaves out the others: ``pip install .``, as the Dockerfile
runs it, would install a service without its schemas), and the service's static files are its
package data (setuptools warns of a data directory that is not a listed package)."""

from __future__ import annotations

import fnmatch
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CONFIG = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def _importable(top: str, where: Path) -> set[str]:
    """``top`` and every directory below ``where`` that Python could import as a package."""
    found = {top}
    for d in where.rglob("*"):
        parts = d.relative_to(where).parts
        if d.is_dir() and all(p.isidentifier() for p in parts) and "__pycache__" not in parts:
            found.add(".".join((top, *parts)))
    return found


def test_every_importable_directory_is_a_listed_package() -> None:
    dirs = CONFIG["package-dir"]
    expected = _importable("drcore", ROOT / dirs["drcore"])
    expected |= _importable("service", ROOT / dirs["service"])
    assert sorted(CONFIG["packages"]) == sorted(expected)


def test_the_static_files_are_package_data() -> None:
    static = ROOT / "service" / "static"
    files = [p.relative_to(static).as_posix() for p in static.rglob("*") if p.is_file()]
    patterns = CONFIG["package-data"]["service.static"]
    assert files
    assert [f for f in files if not any(fnmatch.fnmatch(f, pat) for pat in patterns)] == []
