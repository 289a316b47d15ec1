"""The service's settings, read from ``DRCORE_*`` environment variables."""

from __future__ import annotations

import json
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

__all__ = ["NAME_MAX_LENGTH", "Settings"]

NAME_MAX_LENGTH = 200
"""The longest ``name`` an aircraft should carry (characters): long enough for any label, short
enough that echoing it back costs nothing."""

LogLevel = Literal["critical", "error", "warning", "info", "debug", "trace"]


class Settings(BaseSettings):
    """Server and limit settings; each field ``x`` is read from ``DRCORE_X``.

    List fields (``cors_origins``, ``api_keys``) are comma-separated in the environment (or a
    JSON list).
    """

    model_config = SettingsConfigDict(env_prefix="DRCORE_", extra="forbid")

    host: str = "127.0.0.1"
    port: int = Field(8000, ge=1, le=65535)
    workers: int = Field(1, ge=1)
    max_batch_items: int = Field(10_000, ge=1)
    # 10,000 aircraft in the row form take about 6 MB of JSON; the limit leaves room for
    # pretty-printed bodies and long names while still refusing absurd uploads early.
    max_body_bytes: int = Field(64 * 1024 * 1024, ge=1)
    max_sweep_points: int = Field(1000, ge=1)
    # Samples of one uncertainty request: a million take some 2-4 s of both cores (all modes and
    # the three default methods); more is refused with a 413 naming ``samples``.
    max_samples: int = Field(1_000_000, ge=1)
    log_level: LogLevel = "info"
    # One JSON line per request on stdout (logger ``service.access``), at level info.
    access_log: bool = True
    cors_origins: Annotated[list[str], NoDecode] = Field(default_factory=list)
    # When set, every route but /healthz, /readyz, /docs and /openapi.json asks for one of these
    # keys (``Authorization: Bearer <key>`` or ``X-API-Key: <key>``); kept out of reprs and logs.
    api_keys: Annotated[list[str], NoDecode] = Field(default_factory=list, repr=False)

    # The compute bound: a batch or a sweep that has not been answered this long after its body
    # arrived (queueing for a slot included) gets a 503. Its thread cannot be interrupted and
    # finishes its work unobserved, holding its slot until then; so at most
    # ``max_concurrent_evaluations`` evaluations, abandoned ones included, run in a worker.
    request_timeout_s: float = Field(30.0, gt=0)
    max_concurrent_evaluations: int = Field(4, ge=1, le=64)

    # Client timeouts: a request's body must arrive within ``body_timeout_s`` of its head, and
    # an answer that its client has not taken a piece of for ``write_timeout_s`` is given up
    # (the application, ``service.middleware``); an idle keep-alive connection is closed after
    # ``keep_alive_timeout_s`` (uvicorn). A request head's time and size are the proxy's
    # (deploy/nginx.conf): uvicorn has no setting for them.
    body_timeout_s: float = Field(60.0, gt=0)
    write_timeout_s: float = Field(60.0, gt=0)
    keep_alive_timeout_s: float = Field(5.0, gt=0)
    # On SIGTERM, requests in flight get this long to finish before the server closes them.
    shutdown_timeout_s: int = Field(30, ge=1)

    # Response memory: the bytes of answers that a worker has produced but its clients have not
    # yet taken (each answer is written a piece at a time, as the client reads). Past this
    # budget a new POST waits up to ``response_wait_s`` for clients to read; then it is answered
    # 503 with Retry-After, before its body is read or evaluated.
    response_buffer_bytes: int = Field(128 * 1024 * 1024, ge=1)
    response_wait_s: float = Field(5.0, gt=0)

    @field_validator("cors_origins", "api_keys", mode="before")
    @classmethod
    def _split_commas(cls, value: Any) -> Any:
        if isinstance(value, str):
            if value.lstrip().startswith("["):  # the JSON list pydantic-settings would take
                return json.loads(value)
            return [item.strip() for item in value.split(",") if item.strip()]
        return value

    @field_validator("log_level", mode="before")
    @classmethod
    def _lower(cls, value: Any) -> Any:
        return value.lower() if isinstance(value, str) else value
