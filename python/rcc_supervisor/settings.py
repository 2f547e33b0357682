"""The effective configuration as the supervisor reads it, the one loader of the package: validated
by the same C++ loader as the executive (`_core.load_config`), so a bad --config or --set is refused
before anything starts, then read back as a nested dict from its complete TOML listing (every key,
defaults included), so the supervisor's numbers and the executive's cannot differ.

The listing writes each real number as the shortest text that reads back to the same double; a
whole number reads back as a TOML integer (1.0 as 1), so a caller that needs a float says float().
"""

from __future__ import annotations

import hashlib
import sys
import tomllib
from dataclasses import dataclass

from . import _core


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
    """Defaults, then each file, then each key=value; exits (code 2) with the loader's message if
    invalid."""
    try:
        config = _core.load_config([str(p) for p in config_files or []], list(overrides or []))
    except _core.ConfigError as error:
        print(f"rcc: invalid configuration: {error}", file=sys.stderr)
        raise SystemExit(2) from error
    text = config.to_toml()
    return Settings(tuple(str(p) for p in config_files or []), tuple(overrides or []), text, tomllib.loads(text))
