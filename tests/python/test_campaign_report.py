"""`rcc campaign report` statistics on rows whose answers are known: Wilson intervals for failure
rates, medians of the per-trial statistics over the trials that ran to their end, the formation
error from SIM_TRUTH, and errors kept apart from failures."""

from __future__ import annotations

import math

import pytest

from rcc_supervisor.campaign.report import format_report, summarize

NAN = math.nan


def row(condition, outcome="ok", mean=NAN, std=NAN, along=NAN, lateral=NAN, kind="", std_raw=NAN,
        law_mean=NAN, law_std=NAN):
    return {"condition": condition, "outcome": outcome, "failure_kind": kind, "mean": mean, "std": std,
            "std_raw": std_raw, "law_error_mean": law_mean, "law_error_std": law_std,
            "iterations": 0, "alignment_error_srr_m": NAN, "alignment_error_srr2k_m": NAN,
            "formation_error_along_m": along, "formation_error_lateral_m": lateral, "wall_s": 1.0}


def test_failure_rate_has_the_wilson_interval_and_errors_are_not_failures():
    rows = ([row("c", mean=0.1 * i, std=0.2, along=0.001 * i, lateral=-0.002) for i in range(8)]
            + [row("c", "failure", kind="formation", along=0.05, lateral=0.0)] * 2
            + [row("c", "error")])
    s = summarize(rows)["c"]
    assert (s["trials"], s["failures"], s["errors"]) == (11, 2, 1)
    assert s["failure_rate"] == pytest.approx(0.2)
    # Wilson score interval for 2 of 10 at 95 %: (0.0567, 0.5098).
    assert s["failure_rate_ci"] == pytest.approx((0.05668, 0.50984), abs=1e-4)
    assert s["failures_by_kind"] == {"formation": 2}


def test_statistics_are_medians_over_the_trials_that_ended_and_the_formation_error_over_all_that_ran():
    rows = ([row("c", mean=m, std=s, along=a, lateral=-a, std_raw=4 * s) for m, s, a in
             ((1.0, 0.5, 0.001), (2.0, 0.6, 0.002), (3.0, 0.7, 0.003), (4.0, 0.8, 0.004), (5.0, 0.9, 0.005))]
            + [row("c", "failure", kind="formation", along=0.100, lateral=-0.100)])
    s = summarize(rows)["c"]
    assert s["mean_median"] == pytest.approx(3.0) and s["std_median"] == pytest.approx(0.7)
    assert s["std_raw_median"] == pytest.approx(2.8)
    assert s["mean_max_abs"] == pytest.approx(5.0)
    low, high = s["mean_median_ci"]
    assert 1.0 <= low <= 3.0 <= high <= 5.0
    # The failed run ran to its (early) end: its drift counts, its wrench statistics do not.
    assert s["formation_along_median_m"] == pytest.approx(0.0035)
    assert s["formation_lateral_median_m"] == pytest.approx(-0.0035)
    assert s["formation_along_max_abs_m"] == pytest.approx(0.100)
    text = format_report({"name": "t", "experiment": "table1", "seed": 1, "trials": 6}, {"c": s})
    assert "formation error at the end (truth, median; chassis, world frame): along +3.5" in text
    assert "lateral -3.5" in text and "largest |100.0|" in text
    assert "over the raw 200 Hz samples: median 2.800" in text


def test_rows_without_a_formation_error_print_no_formation_line():
    rows = [row("c", mean=1.0, std=0.1), row("c", mean=2.0, std=0.2)]
    s = summarize(rows)["c"]
    assert "formation_along_median_m" not in s
    text = format_report({"name": "t", "experiment": "table1", "seed": 1, "trials": 2}, {"c": s})
    assert "formation error" not in text


def test_a_drive_reports_eq5s_error_beside_its_torque_and_a_crab_does_not_repeat_its_force():
    # A drive's T_Z - T_Z0 carries T_FY = l·F_Y besides the law's E_D (Eq. 5): both are reported,
    # E_D's |mean| over the runs that ended. A crab's law error (Eq. 6) is its F_Y - F_Y0 itself.
    drives = [row("d", mean=m, std=0.2, law_mean=e, law_std=0.1 + 0.01 * i)
              for i, (m, e) in enumerate(((0.30, -0.05), (-0.10, 0.02), (0.05, 0.04)))]
    drives.append(row("d", "failure", kind="formation", law_mean=9.0, law_std=9.0))
    s = summarize(drives)["d"]
    assert s["law_mean_median_abs"] == pytest.approx(0.04) and s["law_mean_max_abs"] == pytest.approx(0.05)
    assert s["law_std_median"] == pytest.approx(0.11) and s["law_std_max"] == pytest.approx(0.12)
    assert s["mean_max_abs"] == pytest.approx(0.30)
    text = format_report({"name": "t", "experiment": "table1", "seed": 1, "trials": 4}, {"d": s})
    assert "E_D = T_Z - T_Z0 - T_FY" in text and "largest 0.050" in text
    crabs = [row("c", mean=m, std=0.3, law_mean=m, law_std=0.3) for m in (1.0, -2.0)]
    s = summarize(crabs)["c"]
    assert "law_mean_max_abs" not in s
    assert "E_D" not in format_report({"name": "t", "experiment": "table2", "seed": 1, "trials": 2}, {"c": s})
