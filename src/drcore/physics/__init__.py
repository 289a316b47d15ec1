"""The physics of one aircraft, beside the paper's equation numbers, compiled with numba.

Every function here takes and returns plain floats, complexes and tuples for a single aircraft;
:mod:`drcore.kernel` runs them over columns (with :mod:`drcore.writers` and
:mod:`drcore.lapack`). Nothing else in drcore computes a number of the report.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_TABLE = Path(__file__).resolve().parent.parent / "input_table.py"
_SOURCES = (_TABLE, _TABLE.parent / "outputs.py", _TABLE.parent / "writers.py")
"""What other files' compiled functions are compiled from: the input table, the output
catalogue (its indices and bits are constants in the writers' and the loop's code) and the
writers (compiled into the loop's)."""


def _drop_stale_cache() -> None:
    """Drop drcore's compiled functions cached on disk when one of :data:`_SOURCES` changed.

    numba checks only the file of the function it caches, but compiled functions read other
    files when they compile: the physics and the kernel the input table (the row layout, the
    plausible ranges), the writers and the loop the output catalogue's indices and bits, the
    loop the writers: an edited one would leave them compiled against the old. The digest of
    these files is kept beside the cache; when it differs, drcore's ``*.nbi`` and ``*.nbc``
    files there are removed (and compiled again on first use). A read-only installation keeps
    its cache as it is.
    """
    try:
        digest = hashlib.sha256(b"".join(p.read_bytes() for p in _SOURCES)).hexdigest()
        cache_dir = os.environ.get("NUMBA_CACHE_DIR", "")  # numba's documented setting
        if cache_dir:
            root = Path(cache_dir)
            dirs = [d for d in root.glob("*") if d.name.split("_")[0] in ("drcore", "physics")]
        else:
            root = _TABLE.parent / "__pycache__"
            dirs = [root, _TABLE.parent / "physics" / "__pycache__"]
        stamp = root / "drcore-input-table.sha256"
        if stamp.is_file() and stamp.read_text() == digest:
            return
        for d in dirs:
            for f in (*d.glob("*.nbi"), *d.glob("*.nbc")):
                f.unlink()
        root.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest)
    except OSError:
        pass


_drop_stale_cache()
