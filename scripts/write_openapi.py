"""Write ``openapi/openapi.json`` from the app, in the form a test compares with what it serves.

Run after any change to a route or a schema: ``python scripts/write_openapi.py`` (``make openapi``).
"""

from __future__ import annotations

import sys
from pathlib import Path

from service.config import Settings
from service.main import create_app
from service.openapi import render_openapi

OUTPUT = Path(__file__).resolve().parent.parent / "openapi" / "openapi.json"


def main() -> int:
    """Write the document; report whether it changed."""
    text = render_openapi(create_app(Settings()).openapi())
    old = OUTPUT.read_text(encoding="utf-8") if OUTPUT.exists() else None
    OUTPUT.parent.mkdir(parents=True, exist_ok=True)
    OUTPUT.write_text(text, encoding="utf-8")
    print(f"{OUTPUT.name}: {'unchanged' if old == text else 'written'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
