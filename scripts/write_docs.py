"""Write the docs generated from drcore's tables: ``docs/inputs.md`` from the input table.

Run after any change to ``drcore/input_table.py``: ``python scripts/write_docs.py``; a test
fails when the committed file differs.
"""

from __future__ import annotations

import sys
from pathlib import Path

from drcore.input_table import document

OUTPUT = Path(__file__).resolve().parent.parent / "docs" / "inputs.md"


def main() -> int:
    """Write the file; report whether it changed."""
    text = document()
    old = OUTPUT.read_text(encoding="utf-8") if OUTPUT.exists() else None
    OUTPUT.write_text(text, encoding="utf-8")
    print(f"{OUTPUT.name}: {'unchanged' if old == text else 'written'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
