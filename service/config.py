"""The service's settings, read from ``DRCORE_*`` environment variables."""

from __future__ import annotations

import json
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

__all__ = ["Settings"]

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
    log_level: LogLevel = "info"
    cors_origins: Annotated[list[str], NoDecode] = Field(default_factory=list)
    # Reserved for authentication, which is not implemented yet; kept out of reprs and logs.
    api_keys: Annotated[list[str], NoDecode] = Field(default_factory=list, repr=False)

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
