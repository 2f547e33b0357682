"""`rcc build`: the main job, the four-sided structure beam after beam with no operator
(construction/build_run.py), on the build site (config/scenarios/build.toml).

Starts lcm-logger and rcc-executive as `rcc run` does (commands/run.py: process hygiene, the
watched executive, summary.json on every exit path), draws the supervisor's site map from the
world's layout with a survey error (--survey-seed; construction/site_map.py), plans the build
(construction/plan.py) and runs it, printing a line per beam. The run folder holds what a mission
writes plus, in summary.json, "beams" (one row per planned beam) and "structure" (placed,
planned, complete), and build_paths.png (every planned route on the site). Exits 0 only when
every planned beam is seated by the vision check; on a failure the rovers are stopped first and
the summary says which beam, which step and why.
"""

from __future__ import annotations

import signal
import sys
import time
from dataclasses import dataclass, field

from ..alignment import Procedure
from ..construction.build_run import Build, BuildRecord
from ..construction.order import build_order
from ..construction.site_map import SiteMap
from ..mission.outcome import ERROR, SUCCESS, MissionFailure
from ..mission.runner import scenario_path
from ..mission.state_publisher import StatePublisher
from ..mission.team_client import TeamClient
from ..mission.truth import TruthMonitor
from ..viewers.run_folder import RunFolder
from . import run as run_command
from .run import IMAGES, EXIT_CODES, Refused, Terminated, _raise_terminated, _signal_name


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


def main(args) -> int:
    try:
        plan = run_command.make_plan(args, scenario_path("build"))
        site = site_map(plan.settings.values, args.survey_seed, args.survey_error_m)
        build_order(site, args.beams)    # refuses a bad --beams before anything starts
        link = run_command.open_link(args, plan)
    except (Refused, ValueError) as refused:
        print(f"rcc build: {refused}", file=sys.stderr)
        return getattr(refused, "code", 2)
    folder = RunFolder.create(args.runs_dir)
    previous_term = signal.signal(signal.SIGTERM, _raise_terminated)
    logger, executive = run_command.start_processes(args, plan, folder)
    wall_start = time.monotonic()
    try:
        ending = build_to_end(args, plan, link, executive, site)
    finally:
        exit_code = run_command.stop_processes(link, executive, logger, folder)
    summary = summarize(args, plan, link, ending, exit_code, time.monotonic() - wall_start)
    written = folder.write(summary, plan.settings)
    written += write_build_figures(folder, plan.settings.values, site, ending.record)
    print_outcome(summary, folder.line(written))
    signal.signal(signal.SIGTERM, previous_term)
    if ending.interrupted:
        return EXIT_CODES[ending.interrupted]
    return 0 if summary["outcome"] == SUCCESS and exit_code == 0 else 1


def site_map(settings: dict, survey_seed: int | None, error_m: float) -> SiteMap:
    """The supervisor's belief of the site: the layout surveyed with an error (none without a seed)."""
    exact = SiteMap.from_settings(settings)
    if survey_seed is None:
        return exact
    return exact.surveyed(survey_seed, position_error_m=error_m)


def build_to_end(args, plan, link, executive, site: SiteMap) -> BuildEnding:
    ending = BuildEnding(site_map={"storage": vars(site.storage), "structure": vars(site.structure)})
    link.watch_executive(executive, silence_s=args.executive_silence_s)
    try:
        with link:
            run_command.connect(args, plan, link, ending)
            fly(args, plan, link, ending, site)
    except MissionFailure as failure:
        ending.outcome, ending.reason = failure.kind, failure.reason
    except (KeyboardInterrupt, Terminated) as stop:
        ending.interrupted = _signal_name(stop)
        ending.outcome, ending.reason = ERROR, f"interrupted by {ending.interrupted} before the build started"
    return ending


def fly(args, plan, link, ending: BuildEnding, site: SiteMap) -> None:
    settings = plan.settings.values
    truth = TruthMonitor(link.lc, link.inbox)
    publisher = StatePublisher(link)
    client = TeamClient.from_settings(link, settings, observe_images=IMAGES[args.images])
    build = Build(client, settings, truth, publisher, site, Procedure(args.procedure), progress=print,
                  place_bias_m=dict(args.place_bias))
    ending.record = build.record
    try:
        build.run(args.beams)
        ending.outcome, ending.reason = SUCCESS, f"{build.record.placed} of {build.record.planned} beams placed"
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
               "beams": [b.row() for b in rec.beams], "site_map": ending.site_map,
               "commands": ending.commands, "wall_s": wall_s, "simulated_s": link.last_executive_utime * 1e-6,
               "executive_exit_code": exit_code, "dropped": link.inbox.summary(), "resends": link.counters.resends,
               "contacts": {"episodes": rec.contact_episodes, "robot": len(rec.robot_contacts()),
                            "list": rec.contacts},
               "paths": rec.paths}
    s = plan.settings
    summary.update(config_files=list(s.files), overrides=list(s.overrides), config_sha256=s.digest, config=s.values)
    return summary


def write_build_figures(folder: RunFolder, settings: dict, site: SiteMap, record: BuildRecord) -> list:
    try:
        from ..construction.figure import draw_plan
        from ..construction.plan import plan_build

        plans = plan_build(site, settings, len(record.beams) or None, check=False)
        return [draw_plan(plans, site, settings, folder.path / "build_paths.png", truth=SiteMap.from_settings(settings))]
    except Exception as error:  # pictures must never hide the outcome
        print(f"rcc build: warning: the build's picture failed: {error}", file=sys.stderr)
        return []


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
