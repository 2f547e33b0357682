"""Every picture the package draws, rendered from a small log (or rows) and checked for what a
reader needs, through matplotlib's own renderer extents rather than pixels: no two pieces of text
overlap, all text lies inside the figure, each axis is labelled with its unit, series have a
legend, each rover has the one colour of figure_style in every figure, and the map is framed on
what it shows. The log is written here with the real message types: two rovers driving along x
past short mission steps (a 3 s grasp between a long storage and a long transport: names written
at each step's start would collide there), wrench samples and the supervisor's states."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import matplotlib.text
import numpy as np
import pytest

from rcc_supervisor import figure_style as style
from rcc_supervisor.campaign.report_plots import paper_band
from rcc_supervisor.campaign.report_plots import plot as campaign_plot
from rcc_supervisor.mission.figures import mission_figures
from rcc_supervisor.settings import load_settings
from rcc_supervisor.status_recorder import RoverSeries
from small_log import STEPS, write_small_log

UNITLESS_LABELS = {"alignment state", "condition", "trials", "alignment iterations per trial"}  # names and counts


@pytest.fixture(scope="module")
def small_log(tmp_path_factory) -> Path:
    return write_small_log(tmp_path_factory.mktemp("figures") / "small.lcmlog")


@pytest.fixture
def drawn(monkeypatch):
    """Every figure handed to figure_style.save, drawn (the renderer has its extents) before it closes."""
    figures = {}
    real_save = style.save

    def keep(plt, fig, path, tight=False):
        fig.savefig(path, dpi=style.DPI)
        fig.canvas.draw()   # again at the figure's own dpi: the extents below are of this drawing
        figures[Path(path).name] = (fig, fig.canvas.get_renderer())
        return path
    monkeypatch.setattr(style, "save", keep)
    yield figures
    monkeypatch.setattr(style, "save", real_save)


def texts(fig) -> list[matplotlib.text.Text]:
    """The text a reader sees: every visible, non-empty Text, tick labels only of the ticks drawn
    (matplotlib keeps labels of ticks outside the view, undrawn). A 3D axes' tick labels are
    left out (their places are projected while drawing, not kept); its labels and title are in."""
    flat = [axis for axis in fig.axes if axis.name != "3d"]
    ticks = {id(t) for axis in fig.axes for a in (axis.xaxis, axis.yaxis, *([axis.zaxis] if axis.name == "3d" else []))
             for tick in a.get_major_ticks() + a.get_minor_ticks() for t in (tick.label1, tick.label2)}
    drawn = {id(t) for axis in flat for a in (axis.xaxis, axis.yaxis)
             for tick in a._update_ticks() for t in (tick.label1, tick.label2)}
    return [t for t in fig.findobj(matplotlib.text.Text)
            if t.get_visible() and t.get_text().strip() and (id(t) not in ticks or id(t) in drawn)]


def check_readable(name: str, fig, renderer) -> None:
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in texts(fig)]
    figure_box = fig.bbox
    for text, box in boxes:
        assert box.x0 >= figure_box.x0 - 1 and box.x1 <= figure_box.x1 + 1 and \
            box.y0 >= figure_box.y0 - 1 and box.y1 <= figure_box.y1 + 1, f"{name}: {text!r} is cut off"
    for (a, box_a), (b, box_b) in itertools.combinations(boxes, 2):
        overlap = min(box_a.x1, box_b.x1) - max(box_a.x0, box_b.x0), min(box_a.y1, box_b.y1) - max(box_a.y0, box_b.y0)
        assert min(overlap) <= 0.5, f"{name}: {a!r} and {b!r} overlap"
    for axis in fig.axes:
        xlabel = axis.get_xlabel() or next((other.get_xlabel() for other in fig.axes if other is not axis
                                            and axis.get_shared_x_axes().joined(axis, other)), "")
        for label in (xlabel, axis.get_ylabel()):
            assert label, f"{name}: an axis without a label"
            assert "(" in label or label in UNITLESS_LABELS, f"{name}: {label!r} names no unit"


def line_colours(fig, label: str) -> set[str]:
    import matplotlib.colors

    return {matplotlib.colors.to_hex(line.get_color()) for axis in fig.axes for line in axis.get_lines()
            if line.get_label() == label}


def test_mission_figures_are_readable_framed_and_in_the_rovers_colours(small_log, tmp_path, drawn):
    world = load_settings([], []).values["world"]
    steps = [{"step": name, "start_utime": int(start * 1e6), "end_utime": int(end * 1e6)} for name, start, end in STEPS]
    written = mission_figures(str(small_log), tmp_path, world, steps)
    assert sorted(p.name for p in written) == ["map_topdown.png", "state_timeline.png", "wrench_phases.png"]
    for name, (fig, renderer) in drawn.items():
        check_readable(name, fig, renderer)
    wrench, _ = drawn["wrench_phases.png"]
    step_legend = [t.get_text() for legend in wrench.legends + [a.get_legend() for a in wrench.axes if a.get_legend()]
                   for t in legend.get_texts()]
    assert [s for s, _, _ in STEPS] == [s for s in step_legend if s in dict((n, 0) for n, _, _ in STEPS)]
    for rover in style.ROVERS:
        assert line_colours(wrench, style.ROVER_LABELS[rover]) == {style.rover_colour(rover)}
    timeline, _ = drawn["state_timeline.png"]
    (axis,) = timeline.axes
    low, high = axis.get_ylim()
    levels = np.concatenate([line.get_ydata() for line in axis.get_lines()])
    assert levels.size and low < levels.min() and levels.max() < high   # every state on a row, END too
    assert "END" in [t.get_text() for t in axis.get_yticklabels()]
    topdown, _ = drawn["map_topdown.png"]
    (ax,) = topdown.axes
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"SRR at the start", "SRR at the end", "SRR2K at the start", "SRR2K at the end", "beams at the end",
            "structure"} <= set(labels)
    # framed on the data: the rovers' paths, the beams and the structure fill the axes to a 0.4 m margin
    xs = np.concatenate([line.get_xdata() for line in ax.get_lines() if len(line.get_xdata())])
    ys = np.concatenate([line.get_ydata() for line in ax.get_lines() if len(line.get_ydata())])
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 == pytest.approx(xs.min() - 0.4) and x1 == pytest.approx(xs.max() + 0.4)
    assert y0 == pytest.approx(ys.min() - 0.4) and y1 == pytest.approx(ys.max() + 0.4)


def test_rcc_log_plots_are_readable_with_their_keys_off_the_data(small_log, tmp_path, drawn):
    from rcc_supervisor.commands.log import plot as log_plot

    written = log_plot(str(small_log), str(tmp_path))
    assert sorted(p.name for p in written) == ["velocity.png", "wrench.png"]
    for name, (fig, renderer) in drawn.items():
        check_readable(name, fig, renderer)
        (key,) = fig.legends
        for axis in fig.axes:   # the key beside the axes, over no data
            assert not key.get_window_extent(renderer).overlaps(axis.get_window_extent(renderer)), name
    wrench, _ = drawn["wrench.png"]
    for rover in style.ROVERS:
        assert line_colours(wrench, style.ROVER_LABELS[rover]) == {style.rover_colour(rover)}


def test_the_top_down_animation_has_a_scale_bar_and_a_key(small_log, tmp_path):
    from PIL import Image

    from rcc_supervisor.viewers import animation, scene
    from rcc_supervisor.viewers.run_log import RunLog

    assert [animation.scale_bar_m(m) for m in (0.001, 0.0125, 0.02)] == [0.1, 2.0, 2.0]
    gif = animation.write_animation(RunLog.load(small_log), tmp_path / "topdown.gif", frame_period_s=60.0)
    with Image.open(gif) as image:
        frame = image.convert("RGB")
    assert {label for label, _ in animation.KEY} >= {"beam carried", "beam stored"}
    # the key's swatch of every colour is in the frame, at the bottom right
    corner = np.asarray(frame)[-120:, -200:].reshape(-1, 3)
    for _label, colour in animation.KEY:
        rgb = np.array([round(255 * c) for c in scene.COLOURS[colour][:3]])
        assert (np.abs(corner.astype(int) - rgb).sum(axis=1) <= 24).any(), f"no {colour} swatch"
    assert scene.COLOURS["beam/carried"] != scene.COLOURS["beam/free"]


def test_a_rovers_label_in_the_animation_is_clear_of_its_drawing_and_inside_the_frame():
    from rcc_supervisor.viewers import animation

    wheels_and_chassis = [(300.0, 200.0), (360.0, 200.0), (360.0, 240.0), (300.0, 240.0), (296.0, 244.0)]
    for above in (True, False):
        u0, v0, u1, v1 = animation.rover_label_box(wheels_and_chassis, (40, 12), above)
        assert (v1 <= 200.0 - animation.LABEL_PAD) if above else (v0 >= 244.0 + animation.LABEL_PAD)
        assert (u1 - u0, v1 - v0) == (40 + 2 * animation.LABEL_PAD, 12 + 2 * animation.LABEL_PAD)
        assert u0 < 328.0 < u1   # centred on the rover
    at_the_edge = [(930.0, animation.BANNER + 2.0), (958.0, animation.BANNER + 30.0)]
    u0, v0, u1, v1 = animation.rover_label_box(at_the_edge, (40, 12), above=True)
    assert u1 <= animation.WIDTH and v0 >= animation.BANNER


def _row(condition, mean, std, outcome="ok", iterations=0, error_m=math.nan):
    return {"condition": condition, "outcome": outcome, "failure_kind": "", "mean": mean, "std": std,
            "iterations": iterations, "alignment_error_srr_m": error_m, "alignment_error_srr2k_m": error_m}


def test_campaign_distributions_have_units_and_the_papers_bands_in_our_sign(tmp_path, drawn):
    rng = np.random.default_rng(1)
    rows = [_row(c, m + 0.1 * rng.normal(), s) for c, m, s in
            [("velocity_control@+300cm", 0.0, 0.1), ("no_control_delay@+300cm", 2.0, 0.64),
             ("no_control_no_delay@+300cm", 0.1, 0.55)] for _ in range(8)]
    assert paper_band("table1", "no_control_delay@+300cm", "mean") == (2.03, 2.30)   # the paper prints -2.30..-2.03
    assert paper_band("table1", "no_control_delay@+300cm", "std") == (0.79, 1.02)
    (path,) = campaign_plot({"experiment": "table1"}, rows, tmp_path)
    fig, renderer = drawn[path.name]
    check_readable(path.name, fig, renderer)
    assert [a.get_ylabel() for a in fig.axes] == ["per-trial mean of follower T_Z - T_Z0 (N·m)",
                                                  "per-trial σ of follower T_Z - T_Z0 (N·m)"]
    mean_axis = fig.axes[0]
    assert [t.get_text() for t in mean_axis.get_xticklabels()] == [
        "no control\ndelay\n+300 cm\nn = 8", "no control\nno delay\n+300 cm\nn = 8", "velocity\ncontrol\n+300 cm\nn = 8"]
    for axis in fig.axes:   # every trial a dot
        assert sum(len(line.get_ydata()) for line in axis.get_lines() if line.get_marker() == "o") == len(rows)
    band = [p for p in mean_axis.collections if p.get_label() == "the paper's range (our sign)"]
    assert band and band[0].get_paths()[0].vertices[:, 1].min() == pytest.approx(2.03)


def test_table2s_eight_conditions_label_their_ticks_without_overlap(tmp_path, drawn):
    keys = ("no_control_delay", "no_control_no_delay", "steering", "velocity_control")
    rows = [_row(f"{key}@{d:+d}cm", 0.5 * k, 5.0 + k) for key in keys for d in (80, -80) for k in range(3)]
    (path,) = campaign_plot({"experiment": "table2"}, rows, tmp_path)
    fig, renderer = drawn[path.name]
    check_readable(path.name, fig, renderer)
    assert [t.get_text() for t in fig.axes[1].get_xticklabels()][:2] == ["no control\ndelay\n+80 cm\nn = 3",
                                                                         "no control\ndelay\n-80 cm\nn = 3"]


def test_a_mission_or_table3_campaign_report_draws_outcomes_iterations_and_errors(tmp_path, drawn):
    rows = [_row("mission", math.nan, math.nan, iterations=8 + k % 3, error_m=0.004 + 0.001 * k) for k in range(9)]
    rows.append(_row("mission", math.nan, math.nan, outcome="failure", iterations=12))
    (path,) = campaign_plot({"experiment": "mission"}, rows, tmp_path)
    fig, renderer = drawn[path.name]
    check_readable(path.name, fig, renderer)
    assert [a.get_ylabel() for a in fig.axes] == ["trials", "alignment iterations per trial",
                                                  "larger grasp-point error (mm)"]
    outcomes, iterations, errors = fig.axes
    key = outcomes.get_legend().get_window_extent(renderer)
    for bar in outcomes.patches:   # the key sits in the headroom, over no bar
        assert not key.overlaps(bar.get_window_extent(renderer)) or bar.get_height() == 0
    for axis in (outcomes, iterations):   # counts on whole numbers
        assert all(float(t).is_integer() for t in axis.get_yticks())
    assert sum(len(line.get_ydata()) for line in iterations.get_lines() if line.get_marker() == "o") == len(rows)
    measured = sum(math.isfinite(r["alignment_error_srr_m"]) for r in rows)   # the failure has no error
    assert sum(len(line.get_ydata()) for line in errors.get_lines() if line.get_marker() == "o") == measured


def test_experiment_figures_draw_each_rover_in_its_colour(tmp_path, drawn):
    from rcc_supervisor.experiments.figures import table1_figures, table2_figures

    def series(offset):
        s = RoverSeries()
        for k in range(300):
            s.time_s.append(k * 0.1)
            s.commanded_velocity_mps.append(0.024 * min(1.0, k / 20))
            s.torque_z_nm.append(offset + 0.1 * math.sin(k / 9))
            s.force_y_n.append(offset + 2.0 * math.cos(k / 7))
        return s
    runs = {c: {(d, 0): {"srr": series(0.0), "srr2k": series(1.0)} for d in (300, -80)}
            for c in ("velocity_control", "no_control_no_delay")}
    table1_figures(runs, tmp_path)
    for name, (fig, renderer) in drawn.items():
        check_readable(name, fig, renderer)
    table2_figures(runs, tmp_path)
    assert len(drawn) > 1
    for name, (fig, renderer) in drawn.items():
        check_readable(name, fig, renderer)
    velocity, _ = drawn["figure7_velocity_drive.png"]
    assert line_colours(velocity, "leader (SRR)") == {style.rover_colour("srr")}
    assert line_colours(velocity, "follower (SRR2K)") == {style.rover_colour("srr2k")}


@pytest.mark.slow
def test_the_figures_of_a_real_missions_log_are_readable(mission_run, tmp_path, drawn):
    import json
    import tomllib

    summary = json.loads((mission_run / "summary.json").read_text())
    world = tomllib.loads((mission_run / "config.toml").read_text())["world"]
    mission_figures(str(mission_run / "rcc.lcmlog"), tmp_path, world, summary["steps"])
    assert len(drawn) == 3
    for name, (fig, renderer) in drawn.items():
        check_readable(name, fig, renderer)


def test_the_builds_figures_are_readable_and_keep_the_rovers_colours_for_the_rovers(tmp_path, drawn):
    from rcc_supervisor.construction.build_figures import COURSE_COLOURS, draw_structure, draw_topdown
    from rcc_supervisor.construction.figure import draw_plan
    from rcc_supervisor.construction.plan import plan_build
    from rcc_supervisor.construction.site_map import SiteMap
    from rcc_supervisor.mission.runner import scenario_path

    values = load_settings([str(scenario_path("build"))], []).values
    site = SiteMap.from_settings(values)
    height = values["world"]["beam"]["height_m"]
    placed = [{"name": "beam4/free", "x_m": 4.85, "y_m": 0.1, "z_m": 1.5 * height, "yaw_rad": 0.0, "seated": True},
              {"name": "beam5/free", "x_m": 5.9, "y_m": -1.15, "z_m": 1.5 * height, "yaw_rad": math.pi / 2,
               "seated": False}]
    trace = [[10.0 * k, 1, -6.0 + 0.5 * k, 0.85, -6.0 + 0.5 * k, -1.0] for k in range(20)]
    summary = {"structure": {"placed": 2, "planned": 2, "seated_by_truth": 1}, "placed_poses": placed, "trace": trace}
    draw_plan(plan_build(site, values, 2, check=False), site, values, tmp_path / "build_plan.png", truth=site)
    draw_topdown(summary, values, tmp_path / "build_topdown.png")
    draw_structure(summary, values, tmp_path / "build_structure.png")
    assert sorted(drawn) == ["build_plan.png", "build_structure.png", "build_topdown.png"]
    for name, (fig, renderer) in drawn.items():
        check_readable(name, fig, renderer)
    rover_colours = {style.rover_colour(r) for r in style.ROVERS}
    import matplotlib.colors

    assert not rover_colours & {matplotlib.colors.to_hex(c) for c in COURSE_COLOURS.values()}
    plan, _ = drawn["build_plan.png"]
    assert not rover_colours & {matplotlib.colors.to_hex(line.get_color()) for line in plan.axes[0].get_lines()}
    topdown, _ = drawn["build_topdown.png"]
    for rover in style.ROVERS:
        assert line_colours(topdown, f"{style.ROVER_LABELS[rover]} chassis path") == {style.rover_colour(rover)}
    structure, _ = drawn["build_structure.png"]
    low, high = structure.axes[1].get_zlim()
    assert (low, high) == (0, pytest.approx(2 * height + 0.1))   # two courses and a margin, not metres of air
