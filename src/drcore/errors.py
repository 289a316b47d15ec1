"""Exceptions raised by drcore.

Every exception drcore raises on purpose subclasses :class:`ValueError`, so a caller that already
handles ``ValueError`` handles drcore's, and the service maps them all with one handler.
"""

from __future__ import annotations

__all__ = ["DrcoreError", "InputError"]


class DrcoreError(ValueError):
    """Base class of drcore's errors."""


class InputError(DrcoreError):
    """An input parameter is missing, of the wrong kind, or outside its domain.

    Parameters
    ----------
    param : str
        The parameter's name as the contract spells it (``"span"``, ``"Cl_pbar"``).
    expected : str
        What it should have been (``"a finite number > 0"``).
    got : str
        What it was, already formatted for a message.
    index : int, optional
        Position in a batch or column, when the input was one of many.
    """

    def __init__(self, param: str, expected: str, got: str, index: int | None = None) -> None:
        self.param = param
        self.expected = expected
        self.got = got
        self.index = index
        where = "" if index is None else f" at index {index}"
        super().__init__(f"Parameter '{param}' must be {expected}; got {got}{where} instead.")
