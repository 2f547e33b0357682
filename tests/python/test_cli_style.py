"""One style for the `rcc` CLI: help text on every option; a quantity's unit ends its option name,
in SI (metres, seconds; angles in degrees), the same way everywhere; every subcommand that loads a
configuration takes --config and --set."""

from __future__ import annotations

import argparse
import re

import pytest

from rcc_supervisor import cli

# Counts, seeds, factors and names: no unit.
DIMENSIONLESS = {"seed", "runs", "trials", "count", "repeats", "timing_pairs", "realtime", "json", "plot",
                 "out", "config", "overrides", "lcm_url", "rover", "png", "procedure", "images", "mcap",
                 "runs_dir", "no_viewer", "carried_beam", "table", "file", "run",
                 "experiment", "workers", "scheduler", "condition", "lcm_port_base", "quiet", "directory",
                 "trial", "key_file", "force", "conditions",
                 "fault", "insecure_no_auth", "foxglove", "web"}  # fault: a spec whose keys carry their units; ports
UNITS = {"m", "s", "deg"}
LOADS_CONFIG = {"run", "experiment", "campaign run", "bench sim", "bench vision", "bench executive",
                "bench campaign"}


def subcommands(parser: argparse.ArgumentParser, prefix: str = ""):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                path = f"{prefix} {name}".strip()
                yield path, sub
                yield from subcommands(sub, path)


ALL = list(subcommands(cli.build_parser()))


def options(parser):
    return [a for a in parser._actions if not isinstance(a, (argparse._HelpAction, argparse._VersionAction,
                                                              argparse._SubParsersAction))]


@pytest.mark.parametrize("path, parser", ALL, ids=[p for p, _ in ALL])
def test_every_option_has_help_and_names_its_unit_in_si(path, parser):
    for action in options(parser):
        name = action.option_strings[-1] if action.option_strings else action.dest
        assert action.help, f"rcc {path} {name}: no help text"
        unit = re.search(r"_([a-z]+)$", action.dest)
        if action.dest in DIMENSIONLESS:
            continue
        assert unit and unit.group(1) in UNITS, f"rcc {path} {name}: no SI unit suffix (-m, -s, -deg)"


def test_every_subcommand_that_loads_a_configuration_takes_config_and_set():
    by_path = dict(ALL)
    for path in LOADS_CONFIG:
        dests = {a.dest for a in options(by_path[path])}
        assert {"config", "overrides"} <= dests, path
