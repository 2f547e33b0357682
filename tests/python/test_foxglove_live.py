"""`rcc run --foxglove PORT`: a real mission served live over Foxglove's WebSocket protocol
(foxglove-sdk's server), received by plain WebSocket clients speaking that protocol while the
mission runs. The first is advertised the scene, the transforms, the wrench, the robot
descriptions and the supervisor's topics with their schemas, subscribes to the scene and SRR2K's
wrench and receives both, their log times advancing in simulated time. A second connects late,
once the first has what it asked for, and still receives each rover's URDF and the scene. The run
folder holds the live view's layout, with a URDF layer per rover."""

from __future__ import annotations

import asyncio
import json
import re
import signal
import struct
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import pytest

pytestmark = pytest.mark.integration

DESCRIBED = ("/srr/robot_description", "/srr2k/robot_description")
SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
MESSAGE_DATA = 0x01   # server binary opcode: subscription id (u32), log time (u64 ns), payload


async def receive_live(url: str, topics: tuple[str, ...], wanted: int, timeout_s: float) -> dict:
    import websockets

    async with websockets.connect(url, subprotocols=SUBPROTOCOLS, max_size=None) as ws:
        advertised, received, subscribed = {}, {t: [] for t in topics}, {}
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and min(len(v) for v in received.values()) < wanted:
            frame = await asyncio.wait_for(ws.recv(), timeout=max(0.1, deadline - time.monotonic()))
            if isinstance(frame, str):
                op = json.loads(frame)
                if op.get("op") == "advertise":
                    for channel in op["channels"]:
                        advertised[channel["topic"]] = channel
                    new = [t for t in topics if t in advertised and t not in subscribed.values()]
                    for topic in new:
                        subscribed[len(subscribed) + 1] = topic
                    if new:
                        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                            {"id": sid, "channelId": advertised[t]["id"]} for sid, t in subscribed.items() if t in new]}))
            elif frame[0] == MESSAGE_DATA:
                sid, log_time = struct.unpack_from("<IQ", frame, 1)
                topic = subscribed[sid]
                payload = frame[13:] if topic.endswith("/robot_description") else b""
                received[topic].append((log_time, len(frame) - 13, payload))
        return {"advertised": advertised, "received": received}


def test_a_running_mission_is_received_live_by_a_websocket_client(lcm_url, tmp_path):
    # Paced at 5x real time (the default mission then takes over a minute of wall time), so that the SIGTERM
    # below lands while the mission runs, however fast or loaded the machine is.
    run = subprocess.Popen([sys.executable, "-m", "rcc_supervisor.cli", "run", "--lcm-url", lcm_url, "--foxglove", "0",
                            "--realtime", "5", "--runs-dir", str(tmp_path)],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        line = run.stdout.readline()
        match = re.search(r"Foxglove live view on (ws://\S+)", line)
        assert match, line
        url = match.group(1)
        got = asyncio.run(receive_live(url, ("/scene", "/srr2k/wrench"), wanted=5, timeout_s=120))
        late = asyncio.run(receive_live(url, DESCRIBED + ("/scene",), wanted=1, timeout_s=60))
        assert run.poll() is None, "the mission ended before the clients had what they asked for"
    finally:
        run.send_signal(signal.SIGTERM)
        out, _ = run.communicate(timeout=60)
    advertised = got["advertised"]
    assert {"/scene", "/tf", "/srr/wrench", "/srr2k/wrench", "/supervisor/state", "/supervisor/log"} <= set(advertised)
    assert advertised["/scene"]["schemaName"] == "foxglove.SceneUpdate"
    assert advertised["/srr2k/wrench"]["schemaName"] == "rcc.derived.wrench_sample"
    for topic, messages in got["received"].items():
        assert len(messages) >= 5, topic
        times = [t for t, _, _ in messages]
        assert times == sorted(times) and times[-1] > times[0], f"{topic}: log times do not advance"
    assert min(size for _, size, _ in got["received"]["/scene"]) > 1000   # the terrain, beams and pads
    assert advertised["/srr/robot_description"]["schemaName"] == "std_msgs/msg/String"
    for topic in DESCRIBED:   # the late client's URDFs: one robot each, named for its rover
        urdf = json.loads(late["received"][topic][0][2])["data"]
        rover = topic.split("/")[1]
        assert ET.fromstring(urdf).get("name") == rover and f'link name="{rover}/chassis"' in urdf, topic
    assert late["received"]["/scene"][0][0] > got["received"]["/scene"][-1][0]   # the scene, still live
    layouts = list(tmp_path.glob("*/foxglove.layout.json"))
    assert len(layouts) == 1
    assert all(topic in layouts[0].read_text() for topic in DESCRIBED)
    assert run.returncode == 143, out[-2000:]   # stopped by SIGTERM, summary written (rcc run's contract)
