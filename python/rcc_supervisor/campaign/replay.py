"""`rcc campaign replay DIR --trial N`: one stored trial again, here, as a normal run folder.

The trial runs on a fresh executive of this process (the campaign's configuration, its own LCM
port) with lcm-logger recording; the folder gets the LCM log, summary.json (the new row beside
the stored one and whether they agree) and the wrench and velocity plots. Agreement means every
column equal except wall_s, worker and attempts: a seeded --fast trial is repeatable.
"""

from __future__ import annotations

import json
import math
import subprocess
import time
from pathlib import Path

from .. import processes
from ..executive_link import with_receive_buffer
from .engine import Campaign, run_trial_task
from .store import ResultStore

VOLATILE = ("wall_s", "worker", "attempts")


def comparable(row: dict) -> dict:
    out = {}
    for key, value in row.items():
        if key in VOLATILE:
            continue
        if isinstance(value, float) and math.isnan(value):
            value = None
        out[key] = value
    return out


def differences(stored: dict, replayed: dict) -> dict:
    a, b = comparable(stored), comparable(replayed)
    return {k: (a.get(k), b.get(k)) for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)}


def replay(directory: str, trial: int, out_root: str = "runs", lcm_port_base: int | None = None) -> dict:
    from ..commands.log import plot
    from . import host as host_module

    store = ResultStore(directory)
    definition = store.definition()
    stored = {int(r["trial"]): r for r in store.rows()}.get(trial)
    if stored is None:
        raise KeyError(f"trial {trial} is not in {directory} (recorded: {len(store.rows())} trial(s))")
    fields = {k: definition[k] for k in ("experiment", "seed", "trials", "lcm_port_base", "max_angle_deg", "name",
                                         "config_hash")}
    fields.update(config_files=tuple(definition["config_files"]), overrides=tuple(definition["overrides"]),
                  conditions=tuple(definition["conditions"]))
    fields["recording"] = True  # every stream into the log; the row must still equal the stored one
    if lcm_port_base is not None:
        fields["lcm_port_base"] = lcm_port_base
    campaign = Campaign(**fields)
    folder = Path(out_root) / f"replay-{Path(directory).name}-trial{trial}-{time.strftime('%Y%m%d-%H%M%S')}"
    folder.mkdir(parents=True, exist_ok=True)
    log_path = folder / "rcc.lcmlog"
    url = host_module.url_for(campaign.lcm_port_base, host_module.worker_index())
    logger = subprocess.Popen([processes.find_lcm_tool("lcm-logger"), f"--lcm-url={with_receive_buffer(url)}", "--quiet", str(log_path)],
                              stdin=subprocess.DEVNULL)
    try:
        time.sleep(0.3)  # the logger subscribes before the first message
        row = run_trial_task(campaign, trial)
    finally:
        if host_module._HOST is not None:
            host_module._HOST.close()
            host_module._HOST = None
        time.sleep(0.3)
        logger.terminate()
        logger.wait(timeout=5)
    stored_clean = {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in stored.items()}
    row_clean = json.loads(json.dumps({k: (None if isinstance(v, float) and math.isnan(v) else v)
                                       for k, v in row.items()}, sort_keys=True))
    diff = differences(stored_clean, row_clean)
    summary = {"campaign": str(directory), "trial": trial, "stored": stored_clean, "replayed": row_clean,
               "identical": not diff, "differences": {k: list(v) for k, v in diff.items()}}
    (folder / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    plot(str(log_path), str(folder))
    summary["folder"] = str(folder)
    return summary
