from collections.abc import Sequence
from typing import Any, overload

@overload
def splice(
    numbers: bytes,
    templates: list[tuple[bytes, ...]],
    choice: list[int],
    before: Sequence[list[bytes]],
    after: Sequence[list[bytes]],
    sep: None = None,
    /,
) -> list[bytes]: ...
@overload
def splice(
    numbers: bytes,
    templates: list[tuple[bytes, ...]],
    choice: list[int],
    before: Sequence[list[bytes]],
    after: Sequence[list[bytes]],
    sep: bytes,
    /,
) -> bytes: ...
def floats(items: list[Any], out: Any, /) -> bool: ...
