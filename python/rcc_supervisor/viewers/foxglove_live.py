"""`rcc run --foxglove [PORT]`: the running mission served live over Foxglove's WebSocket protocol
(foxglove-sdk's server), for Foxglove's "Open connection" (ws://127.0.0.1:PORT).

The topics are those of the MCAP export (viewers/mcap_export.py), with the same messages and
schemas: /scene and /tf (the URDFs' joints too: robot_description.py), /camera/<rover>/<cam> with its
/calibration, /<rover>/velocity, /supervisor/state and /supervisor/log. Two differences keep the
view light on a loaded machine while the executive runs many times faster than real time:
/scene and /tf are sent at most every `scene_period_s` of wall time (the latest SIM_TRUTH), and
/<rover>/wrench sends each action tick's last F/T sample (the MCAP has every sample). And /scene
draws the rovers as boxes (scene.py), since a client that joins late would miss a URDF sent once.

The view listens on an LCM instance of its own in a thread of its own: the mission's link never
waits for it, so a run with the view takes the same decisions as one without (the lockstep is
between the executive and the mission's heartbeats only). Log times are simulated time (ns).
"""

from __future__ import annotations

import threading
import time

import foxglove
import lcm
from foxglove.channels import (
    CameraCalibrationChannel, CompressedImageChannel, FrameTransformsChannel, LogChannel, SceneUpdateChannel,
)

import rcc

from .. import _channels as channels
from ..executive_link import with_receive_buffer
from . import frames, robot_description, scene
from .mcap_export import (
    camera_calibration, compressed_image, decision_log, derived_schema, frame_transforms, scene_update,
    state_payload, velocity_payload, wrench_sample,
)

DEFAULT_PORT = 8765
LISTENED = {channels.SIM_TRUTH: rcc.sim_truth_t, channels.RCC_SUPERVISOR_STATE: rcc.supervisor_state_t,
            channels.RCC_WRENCH_SRR: rcc.wrench_t, channels.RCC_WRENCH_SRR2K: rcc.wrench_t,
            channels.RCC_ROVER_STATUS_SRR: rcc.rover_status_t, channels.RCC_ROVER_STATUS_SRR2K: rcc.rover_status_t,
            channels.RCC_IMAGE_SRR: rcc.image_t, channels.RCC_IMAGE_SRR2K: rcc.image_t}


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

    # -- running ----------------------------------------------------------------------------------
    def start(self) -> LiveView:
        """The server listening (OSError-like RuntimeError from the SDK when the port is taken),
        then the LCM thread."""
        self.context = foxglove.Context()
        self.server = foxglove.start_server(name="rcc", host=self.host, port=self.port, context=self.context)
        self.port = self.server.port
        self._make_channels()
        self._lc = lcm.LCM(with_receive_buffer(self.lcm_url))
        for channel in LISTENED:
            self._lc.subscribe(channel, self._on_message).set_queue_capacity(10_000)
        self._thread = threading.Thread(target=self._spin, name="foxglove-live", daemon=True)
        self._thread.start()
        return self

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
        self._rovers = {rover: scene.rover_shapes(world, rover) for rover in scene.ROVERS}
        self._fixed = robot_description.fixed_transforms(self.config)

    def _count(self, topic: str) -> None:
        self.sent[topic] = self.sent.get(topic, 0) + 1

    def _on_message(self, channel: str, data: bytes) -> None:
        try:
            message = LISTENED[channel].decode(data)
        except Exception:  # a malformed message never takes the view down
            return
        log_time = max(0, getattr(message, "utime", 0)) * 1000
        if isinstance(message, rcc.sim_truth_t):
            now = time.monotonic()
            if now >= self._next_scene_s:
                self._next_scene_s = now + self.scene_period_s
                self._scene.log(scene_update(self.config["world"], message, self._statics, self._rovers), log_time=log_time)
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
