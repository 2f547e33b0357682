"""RCC supervisor: the alignment state machine, the mission, the `rcc` CLI and the tools.

The supervisor talks to `rcc-executive` over LCM only, receiving through the compiled receive
gate (gated_lcm.py). The compiled module `_core` (control laws, config, world, vision, the gate)
and the generated `_channels` live beside this file once built; in
a source checkout, `PYTHONPATH=python:build/<dir>/pythonpath` finds them there (see below).
"""

from pkgutil import extend_path

# Lets the build tree's pythonpath/rcc_supervisor (with _core and _channels) join this package
# when running from source; a no-op in an installed wheel.
__path__ = extend_path(__path__, __name__)

try:
    from importlib.metadata import PackageNotFoundError, version

    __version__ = version("rcc-supervisor")
except PackageNotFoundError:  # running from a source tree without installing
    __version__ = "0.0.0"

_API = ("Team", "STEPS", "Observation", "Wrench", "MissionResult", "MissionFailure", "quiet_lcm_url",
        "scenario_file")


def __getattr__(name: str):
    """`from rcc_supervisor import Team` (and the rest of rcc_supervisor.api), imported on first
    use so that `rcc --help` does not load the executive's bindings."""
    if name in _API:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
