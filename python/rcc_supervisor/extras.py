"""The optional parts of the install (pyproject.toml's extras) and the modules that need them.

The base install runs the executive, the mission, the experiments and the CLI. `[viewers]` adds
Rerun, Foxglove's SDK and MCAP (rcc view, rcc log export); `[campaign]` adds Dask, pyarrow, rich
and SciPy (rcc campaign, rcc bench campaign); `[pandas]` the API's DataFrames
(Team.status_frame, Wrench.dataframe); `[all]` all three. A command whose extra is missing ends
with one line naming the extra to install, never a traceback (cli.main)."""

from __future__ import annotations

# Top-level module name -> the extra that installs it.
EXTRA_OF_MODULE = {
    "rerun": "viewers", "foxglove": "viewers", "mcap": "viewers",
    "dask": "campaign", "distributed": "campaign", "pyarrow": "campaign", "rich": "campaign",
    "scipy": "campaign", "pandas": "pandas",
}


def missing_extra(error: ModuleNotFoundError) -> str | None:
    """The extra whose absence raised `error`, or None when it is not an extra's module."""
    return EXTRA_OF_MODULE.get((error.name or "").split(".")[0])


def advice(command: str, error: ModuleNotFoundError) -> str:
    """One line: which extra `command` needs and how to install it."""
    extra = missing_extra(error)
    return (f"rcc {command} needs the [{extra}] extra ({error.name} is not installed): "
            f"pip install 'rcc-supervisor[{extra}]' (or [all] for every command)")
