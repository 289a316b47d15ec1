# openapi-python-client's configuration for this spec (docs/http.md, "Generated clients"):
#   openapi-python-client generate --path openapi/openapi.json --config openapi/python-client.yaml
# The pictures (image/svg+xml) are read as text. After generating, `ruff format` alone: the
# generator's default hook also runs `ruff check --fix-only`, which (ruff 0.17) rewrites its
# client's `__exit__(self, *args: Any, ...)` to `*args: object`, and mypy --strict then rejects
# the call it forwards to httpx.
content_type_overrides:
  image/svg+xml: text/plain
post_hooks:
  - ruff format .
