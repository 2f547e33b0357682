"""The golden set: a few seeded campaigns of Tables I-III and the mission whose rows are pinned in
tests/golden/campaign_rows.json, so that a change meant to keep behaviour (a refactor) is checked
row for row, digit for digit.

  python tools/golden_rows.py run DIR [--lcm-port-base P]   run the pinned campaigns into DIR
  python tools/golden_rows.py check DIR                    compare DIR's rows with the pinned ones
  python tools/golden_rows.py write DIR                    pin DIR's rows (after a change that is
                                                           meant to move them; say why in the commit)

Rows are matched by (condition, repetition), what defines a trial's world and procedure, so a
new condition beside the pinned ones moves no pinned row. Every column is compared but the ones
that describe the run rather than the trial: trial (the index, which a new condition renumbers),
wall_s, worker, attempts and campaign (the store's own bookkeeping), and version and config_hash
(they change with any new key or release, not with behaviour). Floats must be equal to the last
bit; NaN equals NaN. A measured row no pinned row matches is a difference too.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PINNED = ROOT / "tests" / "golden" / "campaign_rows.json"

# (experiment, repetitions per condition, seed): 12 + 16 + 4 + 1 trials, about 50 s on one
# worker (a row does not depend on the worker or their number: tests/python/test_campaign.py).
CAMPAIGNS = (("table1", 3, 11), ("table2", 2, 11), ("table3", 2, 11), ("mission", 1, 11))
IGNORED = ("trial", "wall_s", "worker", "attempts", "campaign", "version", "config_hash")


def run(directory: Path, lcm_port_base: int, extra: list[str] | None = None) -> None:
    """Runs each pinned campaign into directory/<experiment> on one worker."""
    for experiment, trials, seed in CAMPAIGNS:
        command = [sys.executable, "-m", "rcc_supervisor.cli", "campaign", "run", experiment,
                   "--trials", str(trials), "--seed", str(seed), "--workers", "1", "--quiet",
                   "--lcm-port-base", str(lcm_port_base), "--out-dir", str(directory / experiment), *(extra or [])]
        done = subprocess.run(command, capture_output=True, text=True, timeout=1800)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed:\n{done.stdout[-2000:]}\n{done.stderr[-4000:]}")


def rows_of(directory: Path) -> dict[str, list[dict]]:
    """Each campaign's rows, by trial, without the ignored columns; NaN as None."""
    from rcc_supervisor.campaign.store import ResultStore

    out = {}
    for experiment, _trials, _seed in CAMPAIGNS:
        rows = ResultStore(directory / experiment).rows()
        out[experiment] = [{k: v for k, v in sorted(row.items()) if k not in IGNORED} for row in rows]
    return out


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


def differences(pinned: dict, measured: dict) -> list[str]:
    """Every cell where measured differs from pinned, as 'experiment trial N column: pinned -> measured'."""
    found = []
    for experiment, rows in pinned.items():
        got = {_key(row): row for row in measured.get(experiment, [])}
        want_keys = {_key(row) for row in rows}
        found += [f"{experiment} {key}: measured, not pinned" for key in sorted(set(got) - want_keys)]
        for want in rows:
            key = _key(want)
            have = got.get(key)
            if have is None:
                found.append(f"{experiment} {key}: pinned, not measured")
                continue
            for column in sorted((set(want) | set(have)) - set(IGNORED)):
                if not _same(want.get(column), have.get(column)):
                    found.append(f"{experiment} {key} {column}: {want.get(column)!r} -> {have.get(column)!r}")
    return found


def _key(row: dict) -> tuple[str, int]:
    return (row["condition"], row["repetition"])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("action", choices=("run", "check", "write"))
    parser.add_argument("directory", type=Path)
    parser.add_argument("--lcm-port-base", type=int, default=7900)
    args = parser.parse_args(argv)
    if args.action == "run":
        run(args.directory, args.lcm_port_base)
        return 0
    measured = rows_of(args.directory)
    if args.action == "write":
        PINNED.parent.mkdir(parents=True, exist_ok=True)
        PINNED.write_text(json.dumps({"campaigns": [list(c) for c in CAMPAIGNS], "ignored": list(IGNORED),
                                      "rows": measured}, indent=1, sort_keys=True) + "\n")
        print(f"pinned {sum(len(r) for r in measured.values())} rows in {PINNED}")
        return 0
    found = differences(json.loads(PINNED.read_text())["rows"], measured)
    for line in found:
        print(line)
    print(f"{len(found)} difference(s) from {PINNED.relative_to(ROOT)}")
    return 1 if found else 0


if __name__ == "__main__":
    raise SystemExit(main())
