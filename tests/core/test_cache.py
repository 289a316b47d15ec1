"""drcore's compiled cache follows the input table, the output catalogue and the writers (read
by compiled functions of other files): an edited one drops it."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import drcore

IMPORT = [sys.executable, "-c", "import drcore.physics"]
SRC = Path(drcore.__file__).resolve().parent


def _digest() -> str:
    files = ("input_table.py", "outputs.py", "writers.py")
    return hashlib.sha256(b"".join((SRC / f).read_bytes() for f in files)).hexdigest()


def _cache(root: Path, digest: str) -> list[Path]:
    files = []
    for d in ("drcore_0123", "physics_4567", "other_89ab"):
        (root / d).mkdir(parents=True, exist_ok=True)
        for name in ("f-1.py311.nbi", "f-1.py311.1.nbc"):
            (root / d / name).write_text("cached")
            files.append(root / d / name)
    (root / "drcore-input-table.sha256").write_text(digest)
    return files


def test_a_changed_source_drops_drcores_cache_and_only_it(tmp_path: Path) -> None:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    files = _cache(tmp_path, "the digest of other sources")
    subprocess.run(IMPORT, env=env, check=True, timeout=120)
    assert [f.parent.name for f in files if f.exists()] == ["other_89ab", "other_89ab"]
    digest = _digest()
    assert (tmp_path / "drcore-input-table.sha256").read_text() == digest


def test_the_same_sources_keep_the_cache(tmp_path: Path) -> None:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    digest = _digest()
    files = _cache(tmp_path, digest)
    subprocess.run(IMPORT, env=env, check=True, timeout=120)
    assert all(f.exists() for f in files)
