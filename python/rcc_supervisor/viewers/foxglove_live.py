"""`rcc run --foxglove [PORT]`: the running mission served live over Foxglove's WebSocket protocol
(foxglove-sdk's server), for Foxglove's "Open connection" (ws://127.0.0.1:PORT).

The topics are those of the MCAP export (viewers/mcap_export.py), with the same messages and
schemas: /<rover>/robot_description (each rover's URDF: robot_description.py), /scene (terrain,
pads and beams; the rovers are their URDFs) and /tf (the URDFs' joints too), /camera/<rover>/<cam>
with its /calibration, /<rover>/velocity, /supervisor/state and /supervisor/log. The URDF is sent
again each time a client subscribes to its topic (the server listener's on_subscribe), so a client
that connects at any time, or several, gets it; the layout of the export (foxglove_layout.py, its
URDF layers) serves the live view too. Two differences keep the view light on a loaded machine
while the executive runs many times faster than real time: /scene and /tf are sent at most every
`scene_period_s` of wall time (the latest SIM_TRUTH), and /<rover>/wrench sends each action
tick's last F/T sample (the MCAP has every sample).

The view listens on an LCM instance of its own in a thread of its own: the mission's link never
waits for it, so a run with the view takes the same decisions as one without (the lockstep is
between the executive and the mission's heartbeats only). Log times are simulated time (ns).
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

import foxglove
import lcm
from foxglove.websocket import ServerListener
from foxglove.channels import (
    CameraCalibrationChannel, CompressedImageChannel, FrameTransformsChannel, LogChannel, SceneUpdateChannel,
)

import rcc

from .. import _channels as channels
from ..executive_link import with_receive_buffer
from . import frames, robot_description, scene
from .foxglove_layout import layout_json
from .mcap_export import (
    camera_calibration, compressed_image, decision_log, derived_schema, frame_transforms, scene_update,
    state_payload, velocity_payload, wrench_sample,
)

DEFAULT_PORT = 8765
LISTENED = {channels.SIM_TRUTH: rcc.sim_truth_t, channels.RCC_SUPERVISOR_STATE: rcc.supervisor_state_t,
            channels.RCC_WRENCH_SRR: rcc.wrench_t, channels.RCC_WRENCH_SRR2K: rcc.wrench_t,
            channels.RCC_ROVER_STATUS_SRR: rcc.rover_status_t, channels.RCC_ROVER_STATUS_SRR2K: rcc.rover_status_t,
            channels.RCC_IMAGE_SRR: rcc.image_t, channels.RCC_IMAGE_SRR2K: rcc.image_t}


class _DescribeOnSubscribe(ServerListener):
    """Sends a rover's URDF to its topic whenever a client subscribes to that topic."""

    def __init__(self, view: LiveView):
        self.view = view

    def on_subscribe(self, client, channel) -> None:
        self.view.describe(channel.topic)


class LiveView:
    def __init__(self, lcm_url: str, config: dict, port: int = DEFAULT_PORT, host: str = "127.0.0.1",
                 scene_period_s: float = 0.1):
        self.lcm_url, self.config, self.port, self.host = lcm_url, config, port, host
        self.scene_period_s = scene_period_s
        self.server = None
        self.sent: dict[str, int] = {}
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._next_scene_s = 0.0
        self._latest_ns = 0   # the latest simulated time received (ns), the URDFs' log time

    # -- running ----------------------------------------------------------------------------------
    def start(self) -> LiveView:
        """The server listening (OSError-like RuntimeError from the SDK when the port is taken),
        then the LCM thread."""
        self.context = foxglove.Context()
        self._make_channels()
        self.server = foxglove.start_server(name="rcc", host=self.host, port=self.port, context=self.context,
                                            server_listener=_DescribeOnSubscribe(self))
        self.port = self.server.port
        self._lc = lcm.LCM(with_receive_buffer(self.lcm_url))
        for channel in LISTENED:
            self._lc.subscribe(channel, self._on_message).set_queue_capacity(10_000)
        self._thread = threading.Thread(target=self._spin, name="foxglove-live", daemon=True)
        self._thread.start()
        return self

    def write_layout(self, path: Path) -> Path:
        """The export's layout (foxglove_layout.py) for these topics, written to `path`."""
        path.write_text(layout_json(sorted(self._images), urdf_topics=sorted(self._descriptions)))
        return path

    @property
    def url(self) -> str:
        return f"ws://{self.host}:{self.port}"

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
        if self.server is not None:
            self.server.stop()
            self.server = None

    def _spin(self) -> None:
        while not self._stop.is_set():
            self._lc.handle_timeout(50)

    # -- channels and messages --------------------------------------------------------------------
    def _make_channels(self) -> None:
        c = self.context
        self._scene = SceneUpdateChannel("/scene", context=c)
        self._tf = FrameTransformsChannel("/tf", context=c)
        self._log = LogChannel("/supervisor/log", context=c)
        self._json = {topic: foxglove.Channel(topic, schema=derived_schema(topic), context=c)
                      for topic in ("/srr/wrench", "/srr2k/wrench", "/srr/velocity", "/srr2k/velocity",
                                    "/supervisor/state")}
        self._images = {f"/camera/{r}/{cam}": CompressedImageChannel(f"/camera/{r}/{cam}", context=c)
                        for r in scene.ROVERS for cam in frames.CAMERAS}
        self._calibrations = {topic: CameraCalibrationChannel(f"{topic}/calibration", context=c)
                              for topic in self._images}
        world = self.config["world"]
        self._statics = scene.static_shapes(world)
        self._no_rovers = {rover: [] for rover in scene.ROVERS}   # the URDFs draw them
        self._fixed = robot_description.fixed_transforms(self.config)
        self._descriptions = {}
        for rover in scene.ROVERS:
            topic = robot_description.TOPIC_FORMAT.format(rover=rover)
            self._descriptions[topic] = (
                foxglove.Channel(topic, schema=robot_description.STRING_SCHEMA, context=c),
                {"data": robot_description.urdf(self.config, rover)})

    def describe(self, topic: str) -> None:
        """The URDF of `topic` sent to its subscribers (any other topic: nothing)."""
        if topic in self._descriptions:
            channel, payload = self._descriptions[topic]
            channel.log(payload, log_time=self._latest_ns)
            self._count(topic)

    def _count(self, topic: str) -> None:
        self.sent[topic] = self.sent.get(topic, 0) + 1

    def _on_message(self, channel: str, data: bytes) -> None:
        try:
            message = LISTENED[channel].decode(data)
        except Exception:  # a malformed message never takes the view down
            return
        log_time = max(0, getattr(message, "utime", 0)) * 1000
        self._latest_ns = max(self._latest_ns, log_time)
        if isinstance(message, rcc.sim_truth_t):
            now = time.monotonic()
            if now >= self._next_scene_s:
                self._next_scene_s = now + self.scene_period_s
                self._scene.log(scene_update(self.config["world"], message, self._statics, self._no_rovers, arms=False),
                                log_time=log_time)
                self._tf.log(frame_transforms(message, self.config, self._fixed), log_time=log_time)
                self._count("/scene")
        elif isinstance(message, rcc.wrench_t) and message.n_samples:
            last = message.n_samples - 1
            self._json[f"/{message.rover}/wrench"].log(wrench_sample(message, last), log_time=message.sample_utime[last] * 1000)
            self._count(f"/{message.rover}/wrench")
        elif isinstance(message, rcc.rover_status_t):
            self._json[f"/{message.rover}/velocity"].log(velocity_payload(message), log_time=log_time)
        elif isinstance(message, rcc.supervisor_state_t):
            self._json["/supervisor/state"].log(state_payload(message), log_time=log_time)
            self._log.log(decision_log(message), log_time=log_time)
        elif isinstance(message, rcc.image_t):
            topic = f"/camera/{message.rover}/{message.camera}"
            if topic in self._images:
                self._images[topic].log(compressed_image(message), log_time=log_time)
                self._calibrations[topic].log(camera_calibration(self.config, message), log_time=log_time)
                self._count(topic)
