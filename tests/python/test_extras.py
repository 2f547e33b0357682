"""The install's extras (pyproject.toml, rcc_supervisor/extras.py): a command whose extra is not
installed ends with one line naming the extra and exit code 2, and the table of modules that
message relies on covers every package of every extra. (The base install itself is checked in a
fresh venv by test_install.py.)"""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from rcc_supervisor.extras import EXTRA_OF_MODULE

ROOT = Path(__file__).resolve().parents[2]
# The importable module of each distribution the extras name.
MODULE_OF_PACKAGE = {"mcap": "mcap", "foxglove-sdk": "foxglove", "rerun-sdk": "rerun", "dask": "dask",
                     "pyarrow": "pyarrow", "rich": "rich", "scipy": "scipy", "pandas": "pandas"}


def run_without(module: str, *argv: str) -> subprocess.CompletedProcess:
    """`rcc ARGV` in a Python where `module` cannot be imported (as if its extra were absent)."""
    code = (f"import sys; sys.modules[{module!r}] = None\n"
            f"from rcc_supervisor import cli\nsys.exit(cli.main({list(argv)!r}))")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(("module", "argv", "extra"), [
    ("rerun", ("view", "nowhere", "--no-viewer"), "viewers"),
    ("pyarrow", ("campaign", "report", "nowhere"), "campaign"),
    ("distributed", ("bench", "campaign", "table1", "--trials", "1"), "campaign"),
])
def test_a_command_without_its_extra_names_the_extra_in_one_line(module, argv, extra):
    done = run_without(module, *argv)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    assert f"needs the [{extra}] extra" in lines[0] and f"rcc-supervisor[{extra}]" in lines[0], lines[0]


def test_every_package_of_every_extra_is_in_the_table_of_modules():
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    for extra in ("viewers", "campaign", "pandas"):
        for requirement in extras[extra]:
            package = requirement.split("[")[0].split(">")[0].split("<")[0].split("=")[0].strip()
            assert EXTRA_OF_MODULE.get(MODULE_OF_PACKAGE[package]) == extra, (extra, package)
