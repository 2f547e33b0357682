"""Prints the requirements of pyproject.toml's [project]: its dependencies and those of the
extras named on the command line (an extra that names the project's own extras, as `all` does,
is expanded), one per line, for `pip install -r`. The Makefile installs them while the C++
compiles; the wheel's own install afterwards finds them satisfied.

    python tools/project_requirements.py all test > build/requirements-run.txt

An unknown extra is an error naming the extras pyproject.toml has."""

from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def requirements(project: dict, extras: list[str]) -> list[str]:
    optional = project.get("optional-dependencies", {})
    own = re.compile(rf"^{re.escape(project['name'])}\[(?P<extras>[^\]]+)\]$")
    wanted, seen, out = list(extras), set(), list(project.get("dependencies", []))
    while wanted:
        extra = wanted.pop(0)
        if extra in seen:
            continue
        if extra not in optional:
            raise SystemExit(f"project_requirements: no extra {extra!r} in {PYPROJECT} "
                             f"(it has: {', '.join(sorted(optional))})")
        seen.add(extra)
        for requirement in optional[extra]:
            match = own.match(requirement.replace(" ", ""))
            if match:
                wanted += match.group("extras").split(",")
            elif requirement not in out:
                out.append(requirement)
    return out


def main(argv: list[str]) -> int:
    project = tomllib.loads(PYPROJECT.read_text())["project"]
    print("\n".join(requirements(project, argv)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
