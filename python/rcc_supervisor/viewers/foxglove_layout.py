"""The Foxglove layout that opens an exported run ready to look at (foxglove-sdk's layouts API).

Left: the 3D scene (/scene, /tf, and a URDF layer per rover from its robot_description topic)
over the camera images. Right, stacked: both rovers' wrist
torque T_Z (N·m) and lateral force F_Y (N) per F/T sample, one plot per unit, the velocities along the motion (commanded and odometry), the
supervisor's states (mission step, alignment state) and its decision log. Import it in Foxglove
with Layouts -> Import from file, then open the .mcap.
"""

from __future__ import annotations

from foxglove import layouts as L

from ..figure_style import ROVERS, rover_colour

COLOURS = {rover: rover_colour(rover) for rover in ROVERS}


def _plot(title: str, series: list[tuple[str, str, str]], y_label: str) -> L.PlotPanel:
    return L.PlotPanel(title=title, config=L.PlotConfig(
        paths=[L.PlotSeries(value=value, label=label, color=colour, timestamp_method="receiveTime")
               for value, label, colour in series],
        show_legend=True, legend_display="top", y_axis_label=y_label, is_synced=True))


def build_layout(image_topics: list[str], urdf_topics: list[str] = ()) -> L.Layout:
    # Each rover's URDF from its topic; its moving joints follow /tf ("transforms").
    layers = {f"urdf-{topic.strip('/').split('/')[0]}": L.BaseRendererUrdfLayerSettings(
        instance_id=f"urdf-{topic.strip('/').split('/')[0]}", label=topic.strip("/").split("/")[0].upper(),
        source_type="topic", topic=topic, control_mode="transforms", display_mode="visual", visible=True)
        for topic in urdf_topics}
    three_d = L.ThreeDeePanel(title="scene (SIM_TRUTH)", config=L.ThreeDeeConfig(
        topics={"/scene": L.BaseRendererSceneUpdateTopicSettings(visible=True)}, layers=layers or None,
        follow_tf="world", fixed_frame="world",
        camera_state=L.ThreeDeeCameraState(distance=14.0, perspective=True, phi=50.0, target=(0.5, 0.0, 0.0),
                                           theta_offset=0.0)))
    images = [L.SplitItem(content=L.ImagePanel(title=topic, config=L.ImageConfig(
        image_mode=L.ImageModeConfig(image_topic=topic)))) for topic in image_topics[:4]]
    left_items = [L.SplitItem(proportion=2, content=three_d)]
    if images:
        left_items.append(L.SplitItem(proportion=1, content=L.SplitContainer(direction="row", items=images)))
    torque = _plot("wrist T_Z (N·m)", [(f"/{r}/wrench.torque_nm.z", f"{r.upper()} T_Z", COLOURS[r]) for r in ROVERS],
                   "N·m")
    force = _plot("wrist F_Y (N)", [(f"/{r}/wrench.force_n.y", f"{r.upper()} F_Y", COLOURS[r]) for r in ROVERS], "N")
    velocity = _plot("velocity along the motion (m/s)",
                     [(f"/{r}/velocity.commanded_mps", f"{r.upper()} commanded", COLOURS[r]) for r in ROVERS]
                     + [(f"/{r}/velocity.actual_mps", f"{r.upper()} odometry", COLOURS[r]) for r in ROVERS], "m/s")
    states = L.StateTransitionsPanel(title="supervisor", config=L.StateTransitionsConfig(paths=[
        L.StateTransitionsSeries(value="/supervisor/state.mission_step", label="mission step",
                                 timestamp_method="receiveTime"),
        L.StateTransitionsSeries(value="/supervisor/state.fsm_state", label="alignment state",
                                 timestamp_method="receiveTime")], is_synced=True))
    decisions = L.LogPanel(title="decisions", config=L.LogConfig(topic_to_render="/supervisor/log", show_name=False))
    right = L.SplitContainer(direction="column", items=[
        L.SplitItem(content=torque), L.SplitItem(content=force), L.SplitItem(content=velocity), L.SplitItem(content=states),
        L.SplitItem(content=decisions)])
    return L.Layout(content=L.SplitContainer(direction="row", items=[
        L.SplitItem(proportion=3, content=L.SplitContainer(direction="column", items=left_items)),
        L.SplitItem(proportion=2, content=right)]))


def layout_json(image_topics: list[str], urdf_topics: list[str] = ()) -> str:
    return build_layout(image_topics, urdf_topics).to_json()
