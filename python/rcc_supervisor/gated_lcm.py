"""The supervisor's LCM: what lcm.LCM offers the supervisor (subscribe, unsubscribe, publish,
handle_timeout) over the compiled receive gate (_core.LcmGate, cpp/gate/include/rcc/gate), which
checks every message on the executive's channels in C++ before Python sees it.

Contract:
  - GatedLcm(url, long_term_key, channel_filter=True): one LCM instance on the URL (RuntimeError
    when LCM cannot open it). On udpm with channel_filter the gate's socket has a kernel filter
    of the subscribed channels (lcm_gate.h): short messages of other channels never reach it. A subscription to a channel the executive publishes (inbox.gate_rule: its type's
    fingerprint, its key rule) hands its handler only the messages that pass the checks of
    Inbox.check (length and fingerprint, then the channel key's mac); any other channel (a
    self-test's, a pattern) hands over every message as lcm.LCM does.
  - Subscriptions to one channel share one subscription of the gate: a message is checked and
    counted once, then handed to each handler in the order they subscribed.
    set_queue_capacity(n) on any of them sets how many passed messages of the channel may wait
    for handle_timeout (the largest asked; one more is dropped and counted as "queue_full").
  - On udpm the gate's own thread reads the socket and checks every packet as it comes, whatever
    this process is doing (lcm_gate.h), so that junk never fills the kernel's buffer.
  - set_session_key(key): from now on answers to this session's commands need the session key's
    mac (session_key.py), as Inbox's do.
  - handle_timeout(ms): waits up to ms for a message that passes and hands every one that has
    passed to its handlers; junk costs C++ only. Returns >0 when it handled anything, 0 when
    nothing came; OSError on a socket or LCM error. A handler's exception propagates (as
    lcm.LCM's does); the messages after it in the batch are handed over at the next call.
  - drops(): channel -> reason -> messages the gate dropped ("malformed", "forged",
    "long_term_key", "queue_full"; "buffer_full" on "(kernel)" without the channel filter only);
    Inbox.summary adds them to its own counts.
  - publish(channel, data) may be called from any thread (the heartbeat's).
  - close(): the gate's receive thread ends and its socket closes; afterwards subscribe and
    handle_timeout raise OSError naming the closed link, drops() still reports, publish still
    publishes (a last STOP may follow). Closing twice is harmless.
"""

from __future__ import annotations

from collections import deque

from . import _core
from .inbox import gate_rule


class Subscription:
    def __init__(self, owner: GatedLcm, channel: str, handler):
        self._owner = owner
        self.channel = channel
        self.handler = handler

    def set_queue_capacity(self, capacity: int) -> None:
        self._owner._set_capacity(self.channel, capacity)


class GatedLcm:
    def __init__(self, url: str, long_term_key: bytes | None, channel_filter: bool = True):
        self._gate = _core.LcmGate(url, channel_filter)
        self._long_term_key = long_term_key
        self._gate.set_keys(long_term_key, None)
        self._handlers: dict[str, list[Subscription]] = {}
        self._capacity: dict[str, int] = {}
        self._pending: deque[tuple[str, str, bytes]] = deque()
        self._closed = False

    def close(self) -> None:
        self._closed = True
        self._pending.clear()
        self._gate.shutdown()

    def set_session_key(self, key: bytes | None) -> None:
        self._gate.set_keys(self._long_term_key, key)

    def subscribe(self, channel: str, handler) -> Subscription:
        if self._closed:
            raise OSError(f"the supervisor's LCM is closed: cannot subscribe to {channel}")
        subscription = Subscription(self, channel, handler)
        if channel not in self._handlers:
            fingerprint, session, anonymous = gate_rule(channel)
            self._gate.open(channel, fingerprint, session, anonymous)
            self._handlers[channel] = []
        self._handlers[channel].append(subscription)
        return subscription

    def unsubscribe(self, subscription: Subscription) -> None:
        handlers = self._handlers.get(subscription.channel, [])
        if subscription in handlers:
            handlers.remove(subscription)
        if not handlers and self._handlers.pop(subscription.channel, None) is not None:
            self._gate.close(subscription.channel)
            self._capacity.pop(subscription.channel, None)

    def _set_capacity(self, channel: str, capacity: int) -> None:
        largest = max(capacity, self._capacity.get(channel, 0))
        self._capacity[channel] = largest
        self._gate.set_capacity(channel, largest)

    def publish(self, channel: str, data: bytes) -> None:
        if self._gate.publish(channel, bytes(data)) != 0:
            raise OSError(f"LCM could not publish on {channel}")

    def handle_timeout(self, timeout_ms: int) -> int:
        if self._closed:
            raise OSError("the supervisor's LCM is closed: nothing more is received")
        handled = len(self._pending)
        if not self._pending:
            handled, messages = self._gate.wait(int(timeout_ms))
            if handled < 0:
                raise OSError("LCM receive failed")
            self._pending.extend(messages)
        while self._pending:
            key, channel, data = self._pending.popleft()
            for subscription in list(self._handlers.get(key, ())):
                subscription.handler(channel, data)
        return handled

    def drops(self) -> dict[str, dict[str, int]]:
        return self._gate.drops()
