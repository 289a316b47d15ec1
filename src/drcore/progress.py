"""Progress bars (tqdm, an optional dependency) for the calls that take long: a client's call
split into many requests (``progress=True``) and the CLI's fleet file (``--progress``)."""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["bar"]

MISSING = "a progress bar needs tqdm, which is not installed: pip install tqdm"


def bar(total: int, unit: str) -> Any:
    """A tqdm bar of ``total`` ``unit`` (on standard error).

    Raises
    ------
    ImportError
        When tqdm is not installed, saying how to install it.

    Examples
    --------
    >>> from drcore.progress import bar
    >>> with bar(3, "aircraft") as b:  # doctest: +SKIP
    ...     b.update(3)
    """
    try:
        tqdm = importlib.import_module("tqdm").tqdm
    except ImportError as exc:
        raise ImportError(MISSING) from exc
    return tqdm(total=total, unit=unit, desc="drcore")
