"""One style for the `rcc` CLI: help text on every option; a quantity's unit ends its option name,
in SI (metres, seconds; angles in degrees), the same way everywhere; every subcommand that loads a
configuration takes --config and --set; one vocabulary for outputs (--out-dir DIR, --out FILE) and
one meaning of --timeout-s, with the old names of outputs still working and saying the new one."""

from __future__ import annotations

import argparse
import re

import pytest

from rcc_supervisor import cli

# Counts, seeds, factors and names: no unit.
DIMENSIONLESS = {"seed", "runs", "trials", "count", "repeats", "timing_pairs", "realtime", "json", "plot",
                 "out", "out_dir", "config", "overrides", "lcm_url", "rover", "png", "procedure", "images", "mcap",
                 "runs_dir", "no_viewer", "carried_beam", "table", "file", "run",
                 "experiment", "workers", "scheduler", "condition", "lcm_port_base", "quiet", "directory",
                 "trial", "key_file", "force", "conditions",
                 "fault", "insecure_no_auth", "lcm_ttl", "foxglove", "web",
                 "beams", "survey_seed", "stop_after", "resume", "attach", "calibration", "poses",
                 "place_bias"}  # fault, place_bias: specs whose keys carry their units; ttl: hops; ports
UNITS = {"m", "s", "deg"}
LOADS_CONFIG = {"run", "build", "calibrate", "experiment", "campaign run", "bench sim", "bench vision", "bench executive",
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


def visible(parser):
    return [a for a in options(parser) if a.help != argparse.SUPPRESS]


def test_outputs_are_out_dir_for_a_folder_and_out_for_a_file_everywhere():
    for path, parser in ALL:
        for action in visible(parser):
            flag = action.option_strings[-1] if action.option_strings else ""
            assert flag not in ("--png", "--plot", "--mcap"), f"rcc {path} {flag}: an output is --out-dir or --out"
            if flag == "--out-dir":
                assert action.metavar == "DIR", f"rcc {path} --out-dir"
            if flag == "--out":
                assert action.metavar == "FILE", f"rcc {path} --out names a file"


def test_timeout_s_means_one_thing_in_every_command():
    helps = {path: a.help for path, parser in ALL for a in visible(parser) if a.dest == "timeout_s"}
    assert {"ping", "run", "observe"} <= set(helps)
    assert all(h.startswith(cli.TIMEOUT_HELP) for h in helps.values()), helps


@pytest.mark.parametrize("old, new, argv", [
    ("--plot", "--out-dir", ["experiment", "table1", "--plot", "DIR"]),
    ("--png", "--out-dir", ["observe", "--png", "DIR"]),
    ("--mcap", "--out", ["log", "export", "run.lcmlog", "--mcap", "DIR"]),
    ("--out", "--out-dir", ["log", "plot", "run.lcmlog", "--out", "DIR"]),
])
def test_an_outputs_old_name_still_works_and_says_its_new_one(old, new, argv, capsys):
    args = cli.build_parser().parse_args(argv)
    assert "DIR" in (getattr(args, "out_dir", None), getattr(args, "out", None))
    assert f"rcc: {old} is deprecated: use {new}" in capsys.readouterr().err
