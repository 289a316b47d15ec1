from collections.abc import Sequence

def splice(
    numbers: bytes,
    templates: list[tuple[bytes, ...]],
    choice: list[int],
    before: Sequence[list[bytes]],
    after: Sequence[list[bytes]],
    /,
) -> list[bytes]: ...
