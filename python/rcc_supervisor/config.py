"""The supervisor's view of the configuration: validated by the same C++ loader the executive
uses (`_core.load_config`), so a bad --config or --set is refused before anything starts."""

from __future__ import annotations

import sys

from . import _core


def load_config(config_files: list[str] | None = None, overrides: list[str] | None = None):
    """Defaults, then each file, then each key=value; exits with the loader's message if invalid."""
    try:
        return _core.load_config([str(p) for p in config_files or []], list(overrides or []))
    except _core.ConfigError as error:
        print(f"rcc: invalid configuration: {error}", file=sys.stderr)
        raise SystemExit(2) from error
