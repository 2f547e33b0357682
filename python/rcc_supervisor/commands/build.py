"""`rcc build`: the main job, the four-sided structure beam after beam with no operator
(construction/build_run.py), on the build site (config/scenarios/build.toml).

Starts lcm-logger and rcc-executive as `rcc run` does (commands/run.py: process hygiene, the
watched executive, summary.json on every exit path), draws the supervisor's site map from the
world's layout with a survey error (--survey-seed; construction/site_map.py), plans the build
(construction/plan.py) and runs it, printing a line per beam. The run folder holds the LCM log,
summary.json ("beams": one row per planned beam; "structure": placed, planned, complete;
"contacts"; "team_at"; the truth trace) and the pictures (build_plan.png, build_topdown.png,
build_structure.png: construction/build_figures.py). Exits 0 only when every planned beam is
seated by the vision check (or, with --stop-after, the build paused there); on a failure the
rovers are stopped first and the summary says which beam, which step and why. --attach uses an
executive already running (its world outlives this process: --stop-after, --resume RUN).
"""

from __future__ import annotations

import json
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import processes
from ..alignment import Procedure
from ..executive_link import with_receive_buffer
from ..construction.build_run import Build, BuildRecord
from ..construction.order import build_order
from ..construction.rack_frame import Anchor
from ..construction.site_map import SiteMap
from ..mission.outcome import ERROR, SUCCESS, MissionFailure
from ..mission.runner import scenario_path
from ..mission.state_publisher import StatePublisher
from ..mission.team_client import TeamClient
from ..mission.truth import TruthMonitor
from ..viewers.run_folder import RunFolder
from . import run as run_command
from .run import IMAGES, EXIT_CODES, Refused, Terminated, _raise_terminated, _signal_name


STOPPED = "stopped"   # --stop-after: paused between two beams, resumable


@dataclass
class BuildEnding:
    outcome: str = ERROR
    reason: str = ""
    interrupted: str | None = None
    record: BuildRecord = field(default_factory=BuildRecord)
    commands: dict = field(default_factory=dict)
    seated_by_truth: int = 0
    site_map: dict = field(default_factory=dict)
    step: str = "start"
    faults: list = field(default_factory=list)


@dataclass(frozen=True)
class Resume:
    """What a stopped run left (--resume RUN: its summary.json): the beams placed, where the team
    stood, and the plan's inputs (seed, survey seed, beams planned), which the resumed run keeps."""

    run_dir: str
    placed: dict
    team_at: str
    survey_seed: int | None
    planned: int
    rack_anchor: dict | None = None
    site_truth: dict | None = None

    @staticmethod
    def read(run_dir: str) -> Resume:
        path = Path(run_dir) / "summary.json"
        try:
            summary = json.loads(path.read_text())
            beams = summary["beams"]
        except (OSError, ValueError, KeyError) as error:
            raise ValueError(f"--resume {run_dir}: no build summary there ({error})") from error
        placed = {b["beam"]: b for b in beams if b["outcome"] == SUCCESS}
        team_at = summary.get("team_at", "")
        if len(placed) < len(beams) and team_at not in ("storage start", "wall approach"):
            raise ValueError(f"--resume {run_dir}: the build stopped mid-beam ({summary.get('reason', '')}); "
                             "it resumes only from between two beams (the team at the rack or at a wall's approach)")
        anchor = summary.get("rack_anchor")
        if anchor is not None:
            try:
                Anchor.of_row(anchor)
            except ValueError as error:
                raise ValueError(f"--resume {run_dir}: {error}") from error
        site_truth = summary.get("site_truth")
        return Resume(str(run_dir), placed, team_at, summary.get("survey_seed"), len(beams), anchor,
                      site_truth if isinstance(site_truth, dict) else None)


def main(args) -> int:
    try:
        resume = Resume.read(args.resume) if args.resume else None
        if resume is not None:
            args.survey_seed, args.beams = resume.survey_seed, resume.planned
        plan = run_command.make_plan(args, scenario_path("build"))
        site = site_map(plan.settings.values, args.survey_seed, args.survey_error_m)
        build_order(site, args.beams)    # refuses a bad --beams before anything starts
        link = run_command.open_link(args, plan)
    except (Refused, ValueError) as refused:
        print(f"rcc build: {refused}", file=sys.stderr)
        return getattr(refused, "code", 2)
    folder = RunFolder.create(args.runs_dir)
    previous_term = signal.signal(signal.SIGTERM, _raise_terminated)
    if args.attach:   # an executive already running keeps its world: only the logger here
        logger = processes.start_logger(with_receive_buffer(args.lcm_url), folder.log_path, exit_with_parent=True)
        executive = None
    else:
        logger, executive = run_command.start_processes(args, plan, folder)
    wall_start = time.monotonic()
    try:
        ending = build_to_end(args, plan, link, executive, site, resume)
    finally:
        exit_code = stop(link, executive, logger, folder)
    summary = summarize(args, plan, link, ending, exit_code, time.monotonic() - wall_start)
    written = write_folder(folder, summary, plan.settings, site, ending.record)
    print_outcome(summary, folder.line(written))
    signal.signal(signal.SIGTERM, previous_term)
    if ending.interrupted:
        return EXIT_CODES[ending.interrupted]
    return 0 if summary["outcome"] in (SUCCESS, STOPPED) and exit_code == 0 else 1


def site_map(settings: dict, survey_seed: int | None, error_m: float) -> SiteMap:
    """The supervisor's belief of the site: the layout surveyed with an error (none without a seed)."""
    exact = SiteMap.from_settings(settings)
    if survey_seed is None:
        return exact
    return exact.surveyed(survey_seed, position_error_m=error_m)


def stop(link, executive, logger, folder: RunFolder) -> int:
    """As `rcc run` stops its processes; an attached executive is left running (exit code 0)."""
    if executive is not None:
        return run_command.stop_processes(link, executive, logger, folder)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    time.sleep(0.5)  # the link is closed: the logger's last flushes (every 100 ms) only
    logger.send_signal(signal.SIGINT)
    logger.wait(timeout=10)
    return 0


def build_to_end(args, plan, link, executive, site: SiteMap, resume: Resume | None = None) -> BuildEnding:
    ending = BuildEnding(site_map={"storage": vars(site.storage), "structure": vars(site.structure)})
    link.watch_executive(executive, silence_s=args.executive_silence_s)
    try:
        with link:
            run_command.connect(args, plan, link, ending)
            fly(args, plan, link, ending, site, resume)
    except MissionFailure as failure:
        ending.outcome, ending.reason = failure.kind, failure.reason
    except (KeyboardInterrupt, Terminated) as stop:
        ending.interrupted = _signal_name(stop)
        ending.outcome, ending.reason = ERROR, f"interrupted by {ending.interrupted} before the build started"
    return ending


def fly(args, plan, link, ending: BuildEnding, site: SiteMap, resume: Resume | None) -> None:
    settings = plan.settings.values
    truth = TruthMonitor(link.lc, link.inbox)
    publisher = StatePublisher(link)
    client = TeamClient.from_settings(link, settings, observe_images=IMAGES[args.images])
    if args.attach:
        # An attached executive may still be owned by the session that stopped: it is free to
        # claim once that owner has been silent for executive.session_timeout_s.
        link.spin(settings["executive"]["session_timeout_s"] + 0.5)
    build = Build(client, settings, truth, publisher, site, Procedure(args.procedure), progress=print,
                  place_bias_m=dict(args.place_bias))
    ending.record = build.record
    try:
        build.run(args.beams, placed=resume.placed if resume else None, team_at=resume.team_at if resume else "",
                  stop_after=args.stop_after, rack_anchor=resume.rack_anchor if resume else None,
                  site_truth=resume.site_truth if resume else None)
        rec = build.record
        if rec.stopped_after is not None:
            ending.outcome = STOPPED
            ending.reason = f"stopped after beam {rec.stopped_after} (--stop-after); {rec.placed} of {rec.planned} placed"
        else:
            ending.outcome, ending.reason = SUCCESS, f"{rec.placed} of {rec.planned} beams placed"
    except MissionFailure as failure:
        ending.outcome, ending.reason = failure.kind, build.where(failure.reason)
        print(f"rcc build: {ending.outcome}: {ending.reason}; stopping the rovers", file=sys.stderr, flush=True)
        run_command._stop_rovers(link)
    except (KeyboardInterrupt, Terminated) as stop:
        ending.interrupted = _signal_name(stop)
        ending.outcome, ending.reason = ERROR, build.where(f"interrupted by {ending.interrupted}")
        print(f"rcc build: {ending.reason}; stopping the rovers", file=sys.stderr, flush=True)
        run_command._stop_rovers(link)
    finally:
        ending.step = build.step
        link.spin(0.3)
        publisher.publish(build.step, "END", build.leader, ending.reason, outcome=ending.outcome)
        link.spin(0.2)
        ending.commands = dict(vars(client.counts))
        ending.seated_by_truth = truth.seated_placed_beams()
        build.close()
        truth.close()
        client.close()
        link.stop_heartbeat()


def summarize(args, plan, link, ending: BuildEnding, exit_code: int, wall_s: float) -> dict:
    rec = ending.record
    summary = {"outcome": ending.outcome, "reason": ending.reason, "seed": args.seed,
               "survey_seed": args.survey_seed, "procedure": args.procedure, "lcm_url": args.lcm_url,
               "structure": {**rec.structure(), "seated_by_truth": ending.seated_by_truth},
               "team_at": rec.team_at, "resumed_from": args.resume, "rack_anchor": rec.rack_anchor,
               "beams": [b.row() for b in rec.beams], "site_map": ending.site_map, "site_truth": rec.site_truth,
               "commands": ending.commands, "wall_s": wall_s, "simulated_s": link.last_executive_utime * 1e-6,
               "executive_exit_code": exit_code, "dropped": link.inbox.summary(), "resends": link.counters.resends,
               "contacts": {"episodes": rec.contact_episodes, "robot": len(rec.robot_contacts()),
                            "list": rec.contacts},
               "paths": rec.paths, "placed_poses": rec.placed_poses, "trace": rec.trace}
    s = plan.settings
    summary.update(config_files=list(s.files), overrides=list(s.overrides), config_sha256=s.digest, config=s.values)
    return summary


def write_folder(folder: RunFolder, summary: dict, settings, site: SiteMap, record: BuildRecord) -> list:
    """summary.json, config.toml and the build's pictures (construction/build_figures.py: from the
    run's truth trace, not the log, which a whole build makes hundreds of MB; `rcc log summary
    RUN/rcc.lcmlog` reports its gaps, `rcc view RUN` and `rcc log export` open it)."""
    (folder.path / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=True) + "\n")
    (folder.path / "config.toml").write_text(settings.toml)
    written = [folder.log_path, folder.path / "summary.json", folder.path / "config.toml"]
    try:
        from ..construction.build_figures import draw_structure, draw_topdown, site_as_built
        from ..construction.figure import draw_plan
        from ..construction.plan import plan_build

        values = settings.values
        plans = plan_build(site, values, len(record.beams) or None, check=False)
        written.append(draw_plan(plans, site, values, folder.path / "build_plan.png", truth=site_as_built(summary, values)))
        written.append(draw_topdown(summary, values, folder.path / "build_topdown.png"))
        written.append(draw_structure(summary, values, folder.path / "build_structure.png"))
    except Exception as error:  # pictures must never hide the outcome
        print(f"rcc build: warning: the build's pictures failed: {error}", file=sys.stderr)
    return written


def print_outcome(summary: dict, folder_line: str) -> None:
    st = summary["structure"]
    print(f"outcome: {summary['outcome']} ({summary['reason']})")
    print(f"structure: {st['placed']} of {st['planned']} beams placed by vision, {st['seated_by_truth']} seated "
          f"by truth; {summary['simulated_s']:.0f} s simulated in {summary['wall_s']:.1f} s wall")
    c = summary["contacts"]
    print(f"contacts with a wall or the rack: {c['robot']} by a robot part, "
          f"{c['episodes'] - c['robot']} by a placed beam's own parts (its cones in the course below)")
    for b in summary["beams"]:
        err = ", ".join(f"{r} {e * 1000:.1f} mm" for r, e in b["alignment_error_m"].items())
        print(f"  beam {b['beam']}: wall {b['wall']} course {b['course']}: {b['outcome']}"
              + (f" ({err})" if err else "") + (f", {b['attempts']} placements" if b["attempts"] > 1 else ""))
    print(folder_line)
