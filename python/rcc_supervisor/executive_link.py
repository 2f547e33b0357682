"""The supervisor's side of the LCM contract with rcc-executive.

One `ExecutiveLink` per supervisor session: it numbers commands (session id, strictly increasing
seq), publishes them on RCC_COMMAND, collects the one acknowledgement and the one result each
command gets, publishes the supervisor heartbeat that feeds the executive's watchdog, and never
lets a message that fails to decode take the process down (it is counted in `decode_errors`).
Every command and heartbeat it publishes is signed (auth.py) with the long-term key - by default
the key file at the configured default path - until `wait_for_executive` has opened the session
(session_key.py: a KIND_HELLO, both sides' nonces, HKDF), and with the session's key from then
on; `insecure_no_auth=True` sends zero macs (only an executive run with --insecure-no-auth takes
them) and warns. It receives through the compiled receive gate (`lc`, gated_lcm.py): on the
executive's channels only a message with the executive's mac reaches Python, junk and forgeries
are dropped and counted in C++; then its `inbox` (inbox.py): an ack, result or executive
heartbeat is taken only once authentic (counted per channel otherwise, never queued for a
decision), acks and results only for a command this session sent, heartbeats only when newer
than the last. Every subscription holds QUEUE_CAPACITY messages, so that junk on a channel cannot
push a real message out of its queue before the gate drops the junk.
"""

from __future__ import annotations

import os
import sys
import threading
import time

import rcc

from . import _channels as channels
from . import auth
from . import session_key as session_keys
from .gated_lcm import GatedLcm
from .inbox import Inbox
from .link_records import Exchange, LinkCounters  # noqa: F401 (Exchange: part of this API)

DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"

LCM_ROUTE_FIX = (
    "LCM udpm needs a loopback multicast route; as root run:\n"
    "  ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo\n"
    "(`make run` and `make test` do this themselves, as root)."
)

RECEIVE_BUFFER_BYTES = 8 * 1024 * 1024
# Authentic messages the gate holds per subscription until Python takes them (LCM's default queue
# is 30). The real rates are a few per command (acks, results, observations), 4-40 heartbeats/s
# and, in --fast, ~600 truth or status messages/s; junk takes no place (the gate drops it at its
# first byte comparison).
QUEUE_CAPACITY = 100_000
ACK_QUEUE_CAPACITY = QUEUE_CAPACITY
MAX_ERRORS_KEPT = 100  # decode error texts kept in LinkCounters.errors (the count goes on)
SILENCE_GRACE_S = 0.2  # s of listening before a silent executive is declared lost (check_executive)
CHECK_PERIOD_S = 0.02  # s between looks at the executive process and its heartbeat age (check_executive)


def with_receive_buffer(url: str, size_bytes: int = RECEIVE_BUFFER_BYTES) -> str:
    """The URL with a large kernel receive buffer (LCM's recv_buf_size option), for receivers of
    bursts: lcm-logger during --fast runs, images of an observation. The kernel caps it at
    net.core.rmem_max, which tools/lcm-multicast-route.sh raises to 8 MB."""
    if "recv_buf_size" in url or not url.startswith("udpm://"):
        return url
    return url + ("&" if "?" in url else "?") + f"recv_buf_size={size_bytes}"


COMMAND_FIELDS = {
    name
    for name in rcc.command_t.__slots__
    if name not in ("utime", "session_id", "seq", "kind", "wall_utime", "mac")
}


class LcmUnavailable(RuntimeError):
    """LCM cannot carry a message from this process back to itself (see LCM_ROUTE_FIX)."""


class NoExecutive(RuntimeError):
    """No executive answered within the timeout."""


class ExecutiveLost(NoExecutive):
    """The watched executive exited, or its heartbeats stopped (watch_executive)."""


def new_session_id() -> int:
    """A random non-zero 63-bit session id (not simulation randomness: no seed applies)."""
    while True:
        value = int.from_bytes(os.urandom(8), "little") & ((1 << 63) - 1)
        if value:
            return value


class ExecutiveLink:
    def __init__(self, lcm_url: str = DEFAULT_LCM_URL, session_id: int | None = None,
                 heartbeat_period_s: float = 0.1, key_file: str | None = None,
                 insecure_no_auth: bool = False, key: bytes | None = None):
        self.lcm_url = lcm_url
        if insecure_no_auth:
            print("rcc: WARNING: insecure, no authentication: commands and heartbeats carry no mac "
                  "(only an executive run with --insecure-no-auth takes them)", file=sys.stderr)
            self.key = None
        else:
            self.key = key if key is not None else auth.load_key(key_file)  # KeyFileError
        self.long_term_key = self.key  # self.key: the key in use (the session's, once opened)
        try:
            # A large receive buffer: an executive in --fast publishes thousands of messages per
            # second, and the acknowledgements and results among them must not be dropped.
            self.lc = GatedLcm(with_receive_buffer(lcm_url), self.key)
        except (RuntimeError, OSError) as error:
            raise LcmUnavailable(f"LCM could not open {lcm_url}: {error}\n{LCM_ROUTE_FIX}") from error
        self.session_id = session_id if session_id is not None else new_session_id()
        self.heartbeat_period_s = heartbeat_period_s
        self.inbox = Inbox(self.key)
        self.inbox.gate = self.lc
        self.counters = LinkCounters(inbox=self.inbox)
        self.last_executive_heartbeat: rcc.heartbeat_t | None = None
        self._executive_process = None     # watch_executive: a child process to poll
        self._executive_silence_s: float | None = None
        self._next_check_s = 0.0
        self._last_executive_beat_s: float | None = None
        self.last_executive_utime = 0
        self._seq = 0
        self._exchanges: dict[int, Exchange] = {}
        self._heartbeat_thread: threading.Thread | None = None
        self._heartbeat_stop = threading.Event()
        self._heartbeat_count = 0
        self._heartbeat_lock = threading.Lock()
        self._subscriptions = [
            self.lc.subscribe(channels.RCC_COMMAND_ACK, self._on_ack),
            self.lc.subscribe(channels.RCC_MOTION_RESULT, self._on_result),
            self.lc.subscribe(channels.RCC_HEARTBEAT_EXECUTIVE, self._on_heartbeat),
        ]
        for subscription in self._subscriptions:
            # LCM's default queue is 30 messages: a burst (or junk) beyond it would push real
            # answers out unseen.
            subscription.set_queue_capacity(QUEUE_CAPACITY)

    def use_session_key(self, key: bytes) -> None:
        """From now on sign with the session's key and take answers only with it (session_key.py)."""
        with self._heartbeat_lock:
            self.key = key
            self.inbox.session_key = key
            self.lc.set_session_key(key)

    @property
    def heartbeat_count(self) -> int:
        """Heartbeats this link has published (the last one's count)."""
        with self._heartbeat_lock:
            return self._heartbeat_count

    @property
    def session_key(self) -> bytes | None:
        return self.inbox.session_key

    def subscribe(self, channel: str, handler):
        """A subscription on this link's LCM with the link's queue capacity (QUEUE_CAPACITY)."""
        subscription = self.lc.subscribe(channel, handler)
        subscription.set_queue_capacity(QUEUE_CAPACITY)
        return subscription

    # -- lifecycle ---------------------------------------------------------------------------
    def close(self) -> None:
        self.stop_heartbeat()
        for subscription in self._subscriptions:
            self.lc.unsubscribe(subscription)
        self._subscriptions = []
        self.lc.close()  # the gate's receive thread and socket

    def __enter__(self) -> ExecutiveLink:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def self_test(self, timeout_s: float = 1.0) -> None:
        """Raise LcmUnavailable unless a message published here comes back within timeout_s."""
        channel = f"RCC_SELFTEST_SUPERVISOR_{os.getpid()}_{id(self)}"
        received = []
        subscription = self.lc.subscribe(channel, lambda _c, data: received.append(data))
        try:
            probe = rcc.heartbeat_t()
            probe.sender = "rcc-supervisor self-test"
            probe.mac = auth.ZERO_MAC
            self.lc.publish(channel, probe.encode())
            deadline = time.monotonic() + timeout_s
            while not received and time.monotonic() < deadline:
                self.lc.handle_timeout(20)
        finally:
            self.lc.unsubscribe(subscription)
        if not received:
            raise LcmUnavailable(
                f"LCM self-test failed: a message published on {self.lcm_url} did not come back "
                f"within {timeout_s} s.\n{LCM_ROUTE_FIX}")

    # -- heartbeat ---------------------------------------------------------------------------
    def start_heartbeat(self) -> None:
        if self._heartbeat_thread is not None:
            return
        self._heartbeat_stop.clear()
        self._heartbeat_thread = threading.Thread(target=self._heartbeat_loop, name="rcc-heartbeat",
                                                  daemon=True)
        self._heartbeat_thread.start()

    def stop_heartbeat(self) -> None:
        if self._heartbeat_thread is None:
            return
        self._heartbeat_stop.set()
        self._heartbeat_thread.join()
        self._heartbeat_thread = None

    def _publish_heartbeat(self) -> None:
        """One heartbeat; its utime acknowledges the newest executive time this process has
        handled (in --fast the executive's world waits for that, executive/lockstep.h)."""
        with self._heartbeat_lock:
            beat = rcc.heartbeat_t()
            beat.utime = self.last_executive_utime
            beat.wall_utime = time.time_ns() // 1000
            beat.sender = "rcc-supervisor"
            beat.version = _version()
            beat.session_id = self.session_id
            self._heartbeat_count += 1
            beat.count = self._heartbeat_count
            self.lc.publish(channels.RCC_HEARTBEAT_SUPERVISOR, auth.sign(beat, self.key))

    def _heartbeat_loop(self) -> None:
        next_beat = time.monotonic()
        while not self._heartbeat_stop.is_set():
            self._publish_heartbeat()
            next_beat += self.heartbeat_period_s
            self._heartbeat_stop.wait(max(0.0, next_beat - time.monotonic()))

    # -- receiving ---------------------------------------------------------------------------
    def _open(self, channel: str, message_type, data: bytes, fresh: bool = False):
        """The authentic message (inbox.py), or None, counted there (a failed decode never takes
        the process down; its text is kept in `counters.errors`)."""
        message = self.inbox.open(channel, message_type, data, fresh)
        if message is None and self.inbox.last_reason == "malformed":
            if len(self.counters.errors) < MAX_ERRORS_KEPT:
                self.counters.errors.append(f"{message_type.__name__} on {channel}: does not decode")
        return message

    def _on_ack(self, channel: str, data: bytes) -> None:
        ack = self._open(channel, rcc.command_ack_t, data)
        if ack is None:
            return
        if ack.session_id != self.session_id:
            return  # another session's business, or an anonymous rejection (session 0)
        exchange = self._exchanges.get(ack.seq)
        if exchange is None:
            self.counters.unmatched_acks += 1
            self.inbox.count(channel, "unbound")
        elif exchange.ack is not None:
            self.counters.duplicate_acks += 1
        else:
            exchange.ack = ack
            exchange.ack_monotonic_s = time.monotonic()
        self.last_executive_utime = max(self.last_executive_utime, ack.utime)

    def _on_result(self, channel: str, data: bytes) -> None:
        result = self._open(channel, rcc.motion_result_t, data)
        if result is None:
            return
        if result.session_id != self.session_id:
            return
        exchange = self._exchanges.get(result.seq)
        if exchange is None:
            self.inbox.count(channel, "unbound")
            return
        if exchange.result is not None:
            self.counters.duplicate_results += 1
        else:
            exchange.result = result
        self.last_executive_utime = max(self.last_executive_utime, result.utime)

    def _on_heartbeat(self, channel: str, data: bytes) -> None:
        beat = self._open(channel, rcc.heartbeat_t, data, fresh=True)
        if beat is None:
            return
        self.counters.executive_heartbeats += 1
        self.last_executive_heartbeat = beat
        self._last_executive_beat_s = time.monotonic()
        if beat.utime < self.last_executive_utime and beat.state == rcc.heartbeat_t.STATE_IDLE:
            self.last_executive_utime = beat.utime  # a rebuilt world: its clock started again
        self.last_executive_utime = max(self.last_executive_utime, beat.utime)
        if self._heartbeat_thread is not None and beat.session_id == self.session_id:
            self._publish_heartbeat()  # echo at once: in --fast the world waits for it

    # -- watching the executive ----------------------------------------------------------------
    def watch_executive(self, process=None, silence_s: float | None = 1.0) -> None:
        """From now on every wait of this link raises ExecutiveLost as soon as `process` (a
        subprocess.Popen, when this process started the executive) has exited, or - once a first
        heartbeat was seen - no executive heartbeat arrived for `silence_s` and none in a
        further SILENCE_GRACE_S of listening. Checked every CHECK_PERIOD_S while waiting."""
        self._executive_process = process
        self._executive_silence_s = silence_s

    def check_executive(self) -> None:
        """Raises ExecutiveLost (see watch_executive). Cheap to call per message: it looks at
        most every CHECK_PERIOD_S."""
        now = time.monotonic()
        if now < self._next_check_s:
            return
        self._next_check_s = now + CHECK_PERIOD_S
        process = self._executive_process
        if process is not None and process.poll() is not None:
            raise ExecutiveLost(f"executive lost: rcc-executive exited with code {process.returncode}"
                                + ("" if self._last_executive_beat_s is not None else " at start-up"))
        silence_s = self._executive_silence_s
        if silence_s is None or self._last_executive_beat_s is None:
            return
        if time.monotonic() - self._last_executive_beat_s > silence_s:
            # Messages queued while this process was busy or not scheduled come first; LCM's own
            # receive thread may not have handed them over yet, so listen briefly before calling
            # the executive lost (a loaded machine is not a lost executive).
            before = self.counters.executive_heartbeats
            grace_end = time.monotonic() + SILENCE_GRACE_S
            while self.counters.executive_heartbeats == before and time.monotonic() < grace_end:
                self.lc.handle_timeout(20)
            silent_s = time.monotonic() - self._last_executive_beat_s
            if silent_s > silence_s:
                raise ExecutiveLost(f"executive lost: no rcc-executive heartbeat for {silent_s:.2f} s "
                                    f"(watch: {silence_s} s)")

    def spin(self, timeout_s: float) -> None:
        """Handle incoming messages for up to timeout_s."""
        deadline = time.monotonic() + timeout_s
        while True:
            self.check_executive()
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return
            self.lc.handle_timeout(max(1, min(50, int(remaining * 1000))))

    def _spin_until(self, predicate, timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while not predicate():
            self.check_executive()
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            self.lc.handle_timeout(max(1, min(50, int(remaining * 1000))))
        return True

    def wait_for_executive(self, timeout_s: float) -> rcc.heartbeat_t:
        """The first executive heartbeat seen after this call; NoExecutive after timeout_s. Then,
        once per link, the session is opened (session_key.open_session: its key derived; with
        the same timeout; NoExecutive when the executive refuses the hello or does not answer it)."""
        before = self.counters.executive_heartbeats
        if not self._spin_until(lambda: self.counters.executive_heartbeats > before, timeout_s):
            raise NoExecutive(f"no rcc-executive heartbeat on {self.lcm_url} within {timeout_s} s")
        if self.session_key is None:
            try:
                session_keys.open_session(self, timeout_s)
            except session_keys.SessionRefused as refused:
                raise NoExecutive(str(refused)) from refused
        return self.last_executive_heartbeat

    # -- sending -----------------------------------------------------------------------------
    def make_command(self, kind: int, seq: int | None = None, **fields) -> rcc.command_t:
        unknown = set(fields) - COMMAND_FIELDS
        if unknown:
            raise ValueError(f"unknown command_t field(s): {sorted(unknown)}")
        command = rcc.command_t()
        command.leader_delay_s = -1.0  # the config default unless a caller says otherwise
        for name, value in fields.items():
            setattr(command, name, value)
        command.utime = self.last_executive_utime
        command.session_id = self.session_id
        if seq is None:
            self._seq += 1
            seq = self._seq
        command.seq = seq
        command.kind = kind
        return command

    def send(self, command: rcc.command_t) -> Exchange:
        """Publish a command (built by make_command, possibly altered by a test)."""
        encoded = auth.sign(command, self.key, wall_utime=time.time_ns() // 1000)
        exchange = Exchange(command=command, sent_monotonic_s=time.monotonic(), encoded=encoded)
        self._exchanges[command.seq] = exchange
        self.lc.publish(channels.RCC_COMMAND, exchange.encoded)
        return exchange

    def resend(self, exchange: Exchange) -> None:
        """Publish the same command again, signed afresh (a new wall_utime and mac, so that it is
        inside the executive's replay window however late). The executive executes a command
        once: a re-sent one (same session, seq and content) gets its original ack, and its result
        once there is one."""
        exchange.resends += 1
        self.counters.resends += 1
        exchange.encoded = auth.sign(exchange.command, self.key, wall_utime=time.time_ns() // 1000)
        self.lc.publish(channels.RCC_COMMAND, exchange.encoded)

    def resend_unacked(self, timeout_s: float, window: int = 16) -> list[Exchange]:
        """Re-send every exchange still without an ack, at most `window` outstanding at a time (a
        burst of re-sends would be lost like the burst it repairs), until all are acked or
        `timeout_s` passes; returns the ones still unacked."""
        deadline = time.monotonic() + timeout_s
        pending = [e for e in self._exchanges.values() if e.ack is None]
        while pending and time.monotonic() < deadline:
            batch, pending = pending[:window], pending[window:]
            for exchange in batch:
                self.resend(exchange)
            self._spin_until(lambda: all(e.ack is not None for e in batch),
                             min(0.2, max(0.0, deadline - time.monotonic())))
            pending += [e for e in batch if e.ack is None]
        return pending

    def publish_raw(self, channel: str, data: bytes) -> None:
        self.lc.publish(channel, data)

    def wait_ack(self, exchange: Exchange, timeout_s: float, resend_after_s: float | None = None
                 ) -> rcc.command_ack_t:
        """The exchange's ack; with `resend_after_s`, the command is re-sent whenever that long
        passes without one (UDP may drop either message), until `timeout_s`."""
        deadline = time.monotonic() + timeout_s
        while True:
            slice_s = min(resend_after_s or timeout_s, deadline - time.monotonic())
            if slice_s > 0 and self._spin_until(lambda: exchange.ack is not None, slice_s):
                return exchange.ack
            if time.monotonic() >= deadline:
                raise NoExecutive(f"no acknowledgement for seq {exchange.command.seq} on {self.lcm_url} "
                                  f"within {timeout_s} s ({exchange.resends} re-send(s))")
            self.resend(exchange)

    def wait_result(self, exchange: Exchange, timeout_s: float, resend_after_s: float | None = None
                    ) -> rcc.motion_result_t:
        """The exchange's result; with `resend_after_s`, the command is re-sent whenever that long
        passes without one, so that a lost result is published again (never re-executed)."""
        deadline = time.monotonic() + timeout_s
        while True:
            slice_s = min(resend_after_s or timeout_s, deadline - time.monotonic())
            if slice_s > 0 and self._spin_until(lambda: exchange.result is not None, slice_s):
                return exchange.result
            if time.monotonic() >= deadline:
                raise TimeoutError(f"no motion result for seq {exchange.command.seq} within {timeout_s} s")
            self.resend(exchange)

    def request(self, kind: int, timeout_s: float = 2.0, resend_after_s: float | None = None,
                **fields) -> Exchange:
        """Send a command and wait for its acknowledgement (re-sent every `resend_after_s`)."""
        exchange = self.send(self.make_command(kind, **fields))
        self.wait_ack(exchange, timeout_s, resend_after_s)
        return exchange

    def exchange(self, seq: int) -> Exchange | None:
        """The exchange of this session's command `seq`, if it sent one."""
        return self._exchanges.get(seq)

    def forget(self, exchange: Exchange) -> None:
        """Drop an exchange from the link's book (a hello's: session_key.py)."""
        self._exchanges.pop(exchange.command.seq, None)

    def exchanges(self) -> list[Exchange]:
        return list(self._exchanges.values())


def _version() -> str:
    from . import __version__

    return __version__
