"""The effective configuration as the supervisor reads it: validated by the same C++ loader as the
executive (`_core.load_config`), then read back as a nested dict from its complete TOML listing
(every key, defaults included), so the supervisor's numbers and the executive's cannot differ."""

from __future__ import annotations

import hashlib
import tomllib
from dataclasses import dataclass

from .config import load_config


@dataclass(frozen=True)
class Settings:
    files: tuple[str, ...]
    overrides: tuple[str, ...]
    toml: str        # every key as "dotted.key = value", in declaration order
    values: dict     # the same, nested

    @property
    def digest(self) -> str:
        """SHA-256 of the effective configuration's listing (for results stores and summaries)."""
        return hashlib.sha256(self.toml.encode()).hexdigest()


def load_settings(config_files: list[str] | None = None, overrides: list[str] | None = None) -> Settings:
    """Defaults, then each file, then each key=value; exits with the loader's message if invalid."""
    config = load_config(config_files, overrides)
    text = config.to_toml()
    return Settings(tuple(str(p) for p in config_files or []), tuple(overrides or []), text, tomllib.loads(text))
