"""The results store of a campaign directory: one row per trial, in Parquet.

Layout of DIR:
  campaign.json    the campaign's definition (experiment, seed, trials, config, version); a
                   campaign re-run with the same DIR must match it, and then resumes
  journal.jsonl    one JSON row per finished trial, appended and flushed as each one arrives: the
                   durable record (a campaign killed at any moment loses no finished trial)
  trials.parquet   the same rows as a table (pyarrow), rewritten from the journal when the
                   campaign ends or is interrupted; open it with pandas, polars or DuckDB

A trial is recorded exactly once: the journal keeps the first row of each trial number and any
later duplicate (a trial re-run after its worker died after finishing it) is dropped.

Columns that tools read: trial (int), seed (int), condition (str), outcome ("ok" | "failure" |
"error"), failure_kind (str, "" when ok), reason (str), mean, std (float, NaN where the trial has
none; std over the run's 20-sample averages, one per action tick, as the paper's tables),
std_raw (the same over the raw 200 Hz F/T samples), law_error_mean and law_error_std (Tables I
and II: the follower law's own error E over the same ticks, Eq. 5's T_Z - T_Z0 - T_FY for a drive,
Eq. 6's F_Y - F_Y0 for a crab), simulated_s, wall_s (float); also campaign,
experiment, repetition, attempts, worker, iterations, stats_ticks, alignment_error_srr_m,
alignment_error_srr2k_m, formation_error_along_m and formation_error_lateral_m (Tables I and II:
the follower's position relative to the leader at the end of the motion minus at its start, from
SIM_TRUTH, in the start's world frame; the grippers' change in the team frame is the statistic
gripper_error_m, [along, lateral]), initial_conditions and statistics (JSON text), version
and config_hash.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

SCHEMA = pa.schema([
    ("campaign", pa.string()), ("experiment", pa.string()), ("trial", pa.int64()), ("seed", pa.int64()),
    ("condition", pa.string()), ("repetition", pa.int64()), ("outcome", pa.string()),
    ("failure_kind", pa.string()), ("reason", pa.string()), ("mean", pa.float64()), ("std", pa.float64()),
    ("std_raw", pa.float64()), ("law_error_mean", pa.float64()), ("law_error_std", pa.float64()),
    ("stats_ticks", pa.int64()), ("iterations", pa.int64()), ("alignment_error_srr_m", pa.float64()),
    ("alignment_error_srr2k_m", pa.float64()), ("formation_error_along_m", pa.float64()),
    ("formation_error_lateral_m", pa.float64()), ("initial_conditions", pa.string()),
    ("statistics", pa.string()), ("simulated_s", pa.float64()), ("wall_s", pa.float64()),
    ("attempts", pa.int64()), ("worker", pa.string()), ("version", pa.string()), ("config_hash", pa.string()),
])
JSON_COLUMNS = ("initial_conditions", "statistics")


class CampaignMismatch(RuntimeError):
    """DIR holds another campaign."""


def _clean(value):
    """JSON cannot hold NaN: store it as null, read it back as NaN."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


class ResultStore:
    def __init__(self, directory: str | Path):
        self.directory = Path(directory)
        self.journal_path = self.directory / "journal.jsonl"
        self.parquet_path = self.directory / "trials.parquet"
        self.definition_path = self.directory / "campaign.json"

    # -- definition --------------------------------------------------------------------------------
    def open(self, definition: dict) -> None:
        """Create DIR for `definition`, or check that DIR already holds the same campaign."""
        self.directory.mkdir(parents=True, exist_ok=True)
        if self.definition_path.exists():
            stored = json.loads(self.definition_path.read_text())
            fixed = ("experiment", "seed", "config_hash", "conditions", "max_angle_deg")
            different = [k for k in fixed if stored.get(k) != definition.get(k)]
            if different:
                raise CampaignMismatch(
                    f"{self.directory} holds another campaign (different {', '.join(different)}): "
                    f"use another --out, or the same experiment, seed and configuration to resume")
            stored["trials"] = max(stored.get("trials", 0), definition["trials"])
            self.definition_path.write_text(json.dumps(stored, indent=2) + "\n")
        else:
            self.definition_path.write_text(json.dumps(definition, indent=2) + "\n")

    def definition(self) -> dict:
        if not self.definition_path.exists():
            raise FileNotFoundError(f"{self.directory} is not a campaign directory (no campaign.json)")
        return json.loads(self.definition_path.read_text())

    # -- rows --------------------------------------------------------------------------------------
    def rows(self) -> list[dict]:
        """Every recorded trial, once each (the first row of a trial number), by trial."""
        if not self.journal_path.exists():
            return []
        seen: dict[int, dict] = {}
        with self.journal_path.open() as journal:
            for line in journal:
                line = line.strip()
                if not line:
                    continue
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut by a kill mid-write: that trial is simply re-run
                seen.setdefault(int(row["trial"]), row)
        return [seen[k] for k in sorted(seen)]

    def finished_trials(self) -> set[int]:
        return {int(r["trial"]) for r in self.rows()}

    def append(self, row: dict) -> bool:
        """Record one finished trial; False (and nothing written) if it is already recorded."""
        if int(row["trial"]) in self._recorded():
            return False
        clean = {k: _clean(v) for k, v in row.items()}
        with self.journal_path.open("a") as journal:
            journal.write(json.dumps(clean, sort_keys=True) + "\n")
            journal.flush()
            os.fsync(journal.fileno())
        self._recorded().add(int(row["trial"]))
        return True

    def _recorded(self) -> set[int]:
        if not hasattr(self, "_recorded_cache"):
            self._recorded_cache = self.finished_trials()
        return self._recorded_cache

    def write_parquet(self) -> Path:
        rows = self.rows()
        columns = {name: [] for name in SCHEMA.names}
        for row in rows:
            for name in SCHEMA.names:
                value = row.get(name)
                if name in JSON_COLUMNS:
                    value = json.dumps(value if value is not None else {}, sort_keys=True)
                elif SCHEMA.field(name).type == pa.float64():
                    value = math.nan if value is None else float(value)
                columns[name].append(value)
        table = pa.table(columns, schema=SCHEMA)
        temporary = self.parquet_path.with_suffix(".parquet.tmp")
        pq.write_table(table, temporary)
        temporary.replace(self.parquet_path)
        return self.parquet_path


def read_table(directory: str | Path) -> pa.Table:
    path = Path(directory) / "trials.parquet"
    if not path.exists():
        store = ResultStore(directory)
        store.definition()
        return pq.read_table(store.write_parquet())
    return pq.read_table(path)
