"""The supervisor's compiled receive gate (gated_lcm.py over _core.LcmGate): junk and forgeries
on the executive's channels are dropped and counted in C++, and a Python handler gets only
authentic messages - in-process (memq://) with keys of the test's own, then across processes
over real LCM: a real rcc-executive answering while tools/lcm_flood.py sends typed junk (the
channel's fingerprint, a wrong mac) to every channel either side subscribes to; and the kernel
filter of each side's receive socket (channel_filter.h), by the kernel's own drop counts."""

from __future__ import annotations

import json
import os
import re
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

import rcc
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth
from rcc_supervisor.executive_link import ExecutiveLink
from rcc_supervisor.gated_lcm import GatedLcm
from rcc_supervisor.inbox import SUPERVISOR_CHANNELS

KEY = bytes(range(1, 33))
SESSION_KEY = bytes(range(50, 82))
WRONG_KEY = bytes(range(2, 34))
FLOOD = Path(__file__).resolve().parents[2] / "tools" / "lcm_flood.py"


def ack(session_id: int, seq: int = 3) -> rcc.command_ack_t:
    a = rcc.command_ack_t()
    a.session_id, a.seq, a.accepted = session_id, seq, True
    return a


def collect(lc: GatedLcm, channel: str) -> list[bytes]:
    got: list[bytes] = []
    lc.subscribe(channel, lambda _channel, data: got.append(data))
    return got


def drain(lc: GatedLcm) -> None:
    while lc.handle_timeout(0) > 0:
        pass


def test_only_authentic_truth_reaches_python_and_the_rest_is_counted_in_cpp():
    lc = GatedLcm("memq://", KEY)
    got = collect(lc, channels.SIM_TRUTH)
    genuine = auth.sign(rcc.sim_truth_t(), KEY, wall_utime=5)
    tampered = bytearray(genuine)
    tampered[9] ^= 1
    for data in (b"", b"\x01" * 30, rcc.heartbeat_t._get_packed_fingerprint() + genuine[8:],
                 auth.sign(rcc.sim_truth_t(), WRONG_KEY, wall_utime=5), bytes(tampered), genuine):
        lc.publish(channels.SIM_TRUTH, data)
    drain(lc)
    assert got == [genuine]
    assert lc.drops() == {channels.SIM_TRUTH: {"malformed": 3, "forged": 2}}


def test_session_answers_need_the_session_key_once_set_and_anonymous_ones_the_long_term_key():
    lc = GatedLcm("memq://", KEY)
    got = collect(lc, channels.RCC_COMMAND_ACK)
    lc.publish(channels.RCC_COMMAND_ACK, auth.sign(ack(7), KEY))  # before the handshake: taken
    drain(lc)
    lc.set_session_key(SESSION_KEY)
    session_answer, anonymous = auth.sign(ack(7), SESSION_KEY), auth.sign(ack(0), KEY)
    for data in (auth.sign(ack(7), KEY), session_answer, anonymous, auth.sign(ack(0), SESSION_KEY)):
        lc.publish(channels.RCC_COMMAND_ACK, data)
    drain(lc)
    assert got[1:] == [session_answer, anonymous] and len(got) == 3
    assert lc.drops() == {channels.RCC_COMMAND_ACK: {"long_term_key": 1, "forged": 1}}


def test_every_handler_of_a_channel_gets_each_message_once_checked_and_a_raw_channel_passes():
    lc = GatedLcm("memq://", None)  # insecure: the shape is checked, not the mac
    first, second = collect(lc, channels.RCC_HEARTBEAT_EXECUTIVE), collect(lc, channels.RCC_HEARTBEAT_EXECUTIVE)
    raw = collect(lc, "RCC_SELFTEST_ANY")
    beat = auth.sign(rcc.heartbeat_t(), None)
    for channel, data in ((channels.RCC_HEARTBEAT_EXECUTIVE, b"junk"), (channels.RCC_HEARTBEAT_EXECUTIVE, beat),
                          ("RCC_SELFTEST_ANY", b"x")):
        lc.publish(channel, data)
    drain(lc)
    assert first == second == [beat] and raw == [b"x"]
    assert lc.drops() == {channels.RCC_HEARTBEAT_EXECUTIVE: {"malformed": 1}}


@pytest.mark.integration
def test_over_udpm_a_fragmented_message_is_joined_then_checked_and_other_packets_counted(lcm_url):
    gate = GatedLcm(lcm_url, KEY)
    got = collect(gate, channels.RCC_IMAGE_SRR)
    sender = GatedLcm(lcm_url, KEY)  # another socket: what a second process would send
    image = rcc.image_t()
    image.rover, image.camera, image.format = "srr", "left", rcc.image_t.FORMAT_PNG
    image.data = os.urandom(50_000)  # LCM sends it as 35 or so fragments
    image.size = len(image.data)
    genuine, forged = auth.sign(image, KEY, wall_utime=1), auth.sign(image, WRONG_KEY, wall_utime=1)
    for data in (forged, genuine):
        sender.publish(channels.RCC_IMAGE_SRR, data)
    group, port = re.match(r"udpm://([0-9.]+):(\d+)", lcm_url).groups()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:  # not LCM's framing at all
        raw.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        raw.sendto(b"junk, no magic", (group, int(port)))
    for _ in range(40):
        if gate.handle_timeout(50) == 0 and got:
            break
    assert got == [genuine]
    assert gate.drops() == {channels.RCC_IMAGE_SRR: {"forged": 1}, "(not LCM)": {"malformed": 1}}


def open_sockets() -> set[str]:
    fds = Path("/proc/self/fd")
    return {os.readlink(fds / fd) for fd in os.listdir(fds)
            if os.path.exists(fds / fd) and os.readlink(fds / fd).startswith("socket:")}


def gate_threads() -> set[str]:
    """The ids of this process's threads named as the gate names its receive thread (the test
    process's other threads, and an earlier link's gate finishing, come and go as they please)."""
    tids = set()
    for task in os.listdir("/proc/self/task"):
        try:
            if Path(f"/proc/self/task/{task}/comm").read_text().strip() == "rcc-gate":
                tids.add(task)
        except FileNotFoundError:  # a thread that ended meanwhile
            pass
    return tids


@pytest.mark.integration
def test_a_closed_link_ends_the_gates_thread_and_closes_its_socket_and_keeps_its_counts(lcm_url):
    before_sockets, before_threads = open_sockets(), gate_threads()
    link = ExecutiveLink(lcm_url, key=KEY)
    receiver = gate_threads() - before_threads
    assert len(receiver) == 1, "the gate receives on a thread of its own"
    group, port = re.match(r"udpm://([0-9.]+):(\d+)", lcm_url).groups()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:
        raw.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        raw.sendto(b"junk, no magic", (group, int(port)))
    for _ in range(40):
        link.lc.handle_timeout(25)
        if link.lc.drops():
            break
    gate_sockets = open_sockets() - before_sockets
    link.close()
    assert not gate_threads() & receiver, "the receive thread ends with the link"
    assert open_sockets() & gate_sockets < gate_sockets, "the gate's own receive socket is closed"
    assert link.lc.drops() == {"(not LCM)": {"malformed": 1}}, "what was counted is still reported"
    with pytest.raises(OSError, match="closed"):
        link.lc.handle_timeout(0)
    link.close()  # twice: harmless


@pytest.mark.integration
def test_what_the_kernel_drops_for_a_full_buffer_is_counted_so_every_packet_is_accounted_for(lcm_url):
    # A socket buffer far too small for a burst: what the receive thread did not read in time
    # the kernel drops, and the gate counts it from the socket's own overflow count (without the
    # channel filter, whose drops the kernel counts in the same count).
    gate = GatedLcm(lcm_url + ("&" if "?" in lcm_url else "?") + "recv_buf_size=2048", KEY, channel_filter=False)
    group, port = re.match(r"udpm://([0-9.]+):(\d+)", lcm_url).groups()
    sent = 3000
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:
        raw.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        for _ in range(sent):
            raw.sendto(b"junk, no magic " * 40, (group, int(port)))
        time.sleep(0.3)  # the receive thread empties the buffer
        raw.sendto(b"the last one", (group, int(port)))  # it carries the count of all before it
    counted = 0
    for _ in range(80):
        gate.handle_timeout(25)
        drops = gate.drops()
        counted = drops.get("(not LCM)", {}).get("malformed", 0) + drops.get("(kernel)", {}).get("buffer_full", 0)
        if counted >= sent + 1:
            break
    assert drops.get("(kernel)", {}).get("buffer_full", 0) > 0, "a 2 KB buffer cannot hold the burst"
    assert counted == sent + 1, f"every packet is read or counted as dropped: {drops}"
    gate.close()


def authentic(channel: str, data: bytes, keys: list[bytes]) -> bool:
    message_type = getattr(rcc, channels.TYPES[channel])
    return data[:8] == message_type._get_packed_fingerprint() and any(auth.verify(data, k) for k in keys)


@pytest.mark.integration
def test_a_flood_from_another_process_stops_in_the_gate_and_the_real_answers_arrive(executive, lcm_url):
    flooder = subprocess.Popen([sys.executable, str(FLOOD), "--lcm-url", lcm_url, "--rate", "5000",
                                "--payload", "typed", "--seconds", "60", "--cpu", "0"],
                               stdout=subprocess.PIPE, text=True)
    seen: list[tuple[str, bytes]] = []
    gated = [c for c in channels.TYPES if c not in SUPERVISOR_CHANNELS]
    try:
        with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
            for channel in gated:
                link.lc.subscribe(channel, lambda c, d: seen.append((c, d)))
            link.wait_for_executive(10.0)
            link.start_heartbeat()
            exchanges = [link.request(rcc.command_t.KIND_PING, timeout_s=5.0, resend_after_s=0.5)
                         for _ in range(5)]
            for junk in (b"", b"\x00" * 50, rcc.command_ack_t._get_packed_fingerprint() + b"\x01" * 60):
                link.publish_raw(channels.RCC_COMMAND_ACK, junk)
            link.spin(1.0)
            link.stop_heartbeat()
    finally:
        flooder.terminate()
        report = json.loads(flooder.communicate(timeout=10)[0])
    assert all(e.ack.accepted for e in exchanges)
    keys = [link.long_term_key, link.session_key]
    assert seen and all(authentic(c, d, keys) for c, d in seen), "junk reached a Python handler"
    dropped = link.inbox.summary()
    flooded = (channels.RCC_COMMAND_ACK, channels.RCC_MOTION_RESULT, channels.RCC_HEARTBEAT_EXECUTIVE,
               channels.RCC_OBSERVATION_SRR, channels.RCC_OBSERVATION_SRR2K, channels.SIM_TRUTH)
    assert all(dropped[c].get("forged", 0) > 0 for c in flooded), dropped
    assert dropped[channels.RCC_COMMAND_ACK]["malformed"] == 2  # the empty one, the wrong fingerprint
    assert sum(dropped[c].get("forged", 0) for c in flooded) <= report["packets"] + 1  # + the typed one
    assert link.counters.forged_acks == dropped[channels.RCC_COMMAND_ACK]["forged"]


def kernel_drops(sockets: set[str]) -> int:
    """The kernel's drop count (/proc/net/udp, last column) summed over these sockets."""
    inodes = {s[len("socket:["):-1] for s in sockets}
    rows = Path("/proc/net/udp").read_text().splitlines()[1:]
    return sum(int(row.split()[-1]) for row in rows if row.split()[9] in inodes)


@pytest.mark.integration
def test_a_short_message_on_a_channel_nobody_reads_is_dropped_by_the_kernel_never_read(lcm_url):
    before = open_sockets()
    gate = GatedLcm(lcm_url, KEY)
    got = []
    gate.subscribe(channels.RCC_COMMAND_ACK, lambda _c, data: got.append(data))
    gate_sockets = open_sockets() - before
    dropped_before = kernel_drops(gate_sockets)
    publisher = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    publisher.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    group, port = re.match(r"udpm://([0-9.]+):(\d+)", lcm_url).groups()

    def short_message(channel: str, payload: bytes) -> bytes:  # LCM's framing: magic, seq, name, NUL
        return b"LC02" + (7).to_bytes(4, "big") + channel.encode() + b"\0" + payload

    for _ in range(100):  # telemetry nobody here reads
        publisher.sendto(short_message(channels.RCC_WRENCH_SRR, b"x" * 64), (group, int(port)))
    publisher.sendto(short_message(channels.RCC_COMMAND_ACK, b"junk"), (group, int(port)))  # read
    for _ in range(80):
        gate.handle_timeout(25)
        if gate.drops():
            break
    publisher.close()
    assert gate.drops() == {channels.RCC_COMMAND_ACK: {"malformed": 1}} and got == []
    assert kernel_drops(gate_sockets) - dropped_before == 100, "the kernel drops the other channel's"
    gate.close()


def process_sockets(pid: int) -> set[str]:
    fds = Path(f"/proc/{pid}/fd")
    links = set()
    for fd in os.listdir(fds):
        try:
            links.add(os.readlink(fds / fd))
        except FileNotFoundError:  # closed meanwhile
            pass
    return {link for link in links if link.startswith("socket:")}


@pytest.mark.integration
@pytest.mark.parametrize("channel_filter", ["true", "false"])
def test_the_executives_own_telemetry_is_dropped_by_the_kernel_at_its_receive_socket(
        executives, lcm_url, channel_filter):
    running = executives.start(lcm_url, overrides=[f"executive.channel_filter={channel_filter}"])
    sockets = process_sockets(running.process.pid)
    before = kernel_drops(sockets)
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.start_heartbeat()
        exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=0.05, velocity_control=True)
        result = link.wait_result(exchange, 60.0)
        link.stop_heartbeat()
    assert result.status == rcc.motion_result_t.STATUS_DONE, result.reason
    dropped = kernel_drops(sockets) - before
    if channel_filter == "true":
        # 2.5 s simulated at 10 Hz: 25 ticks of two wrench batches and two statuses at least.
        assert dropped >= 4 * 25, "its wrenches, statuses and heartbeats never reach its own socket"
    else:
        assert dropped == 0, "without the filter it reads every packet on the group"
