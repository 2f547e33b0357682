"""Per-session keys: HKDF-SHA256 (RFC 5869) of the long-term key with a nonce from each side.

Contract (the executive's side: cpp/executive/include/rcc/executive/session_keys.h):
  - `hkdf_sha256(salt, ikm, info, length)`: RFC 5869 extract-then-expand with HMAC-SHA256 (the
    `hmac` module); an empty salt is 32 zero bytes; length 1..8160, else ValueError.
  - `derive(long_term, session_id, supervisor_nonce, executive_nonce)` =
    hkdf_sha256(salt = supervisor_nonce + executive_nonce, ikm = long_term,
                info = b"rcc session key v1" + session_id as 8 big-endian bytes, 32 bytes).
  - `open_session(link)`: the handshake. The link sends a KIND_HELLO (seq 0, kept out of the
    link's exchanges) with 16 random bytes in session_nonce_high/_low, signed with the long-term key,
    re-sent until acknowledged; the ack (checked
    with the long-term key and bound to the hello's seq) carries the executive's nonce (the same
    two fields). Accepted:
    the link derives the key and from then on signs its commands and heartbeats with it, and its
    inbox takes the executive's answers (acks, results, observations, images) only with it.
    Refused: SessionRefused naming the executive's reason; nothing changes. Without a key
    (insecure) nothing is sent: there is no key to derive from.
"""

from __future__ import annotations

import hmac
import os

import rcc

NONCE_BYTES = 16
INFO_LABEL = b"rcc session key v1"
HASH_BYTES = 32


class SessionRefused(RuntimeError):
    """The executive refused the session's hello."""


def hkdf_sha256(salt: bytes, ikm: bytes, info: bytes, length: int) -> bytes:
    if not 1 <= length <= 255 * HASH_BYTES:
        raise ValueError(f"HKDF-SHA256 length {length} bytes; accepted: 1 to {255 * HASH_BYTES}")
    prk = hmac.digest(salt or bytes(HASH_BYTES), ikm, "sha256")
    block, out = b"", b""
    for counter in range(1, -(-length // HASH_BYTES) + 1):
        block = hmac.digest(prk, block + info + bytes([counter]), "sha256")
        out += block
    return out[:length]


def derive(long_term: bytes, session_id: int, supervisor_nonce: bytes, executive_nonce: bytes) -> bytes:
    info = INFO_LABEL + (session_id & ((1 << 64) - 1)).to_bytes(8, "big")
    return hkdf_sha256(supervisor_nonce + executive_nonce, long_term, info, HASH_BYTES)


def new_nonce() -> bytes:
    """16 random bytes, never all zero (the executive refuses a zero nonce)."""
    while True:
        nonce = os.urandom(NONCE_BYTES)
        if any(nonce):
            return nonce


def halves(nonce: bytes) -> tuple[int, int]:
    """A nonce as the messages carry it: bytes 0-7 and 8-15 as big-endian int64."""
    return (int.from_bytes(nonce[:8], "big", signed=True), int.from_bytes(nonce[8:], "big", signed=True))


def from_halves(high: int, low: int) -> bytes:
    return high.to_bytes(8, "big", signed=True) + low.to_bytes(8, "big", signed=True)


def open_session(link, timeout_s: float = 5.0, resend_after_s: float = 0.5) -> bytes | None:
    """The handshake (see the contract); returns the session key (None without a key)."""
    if link.long_term_key is None:
        return None
    nonce = new_nonce()
    # seq 0: a hello consumes no seq (the executive records none for it), and no command has it.
    high, low = halves(nonce)
    exchange = link.send(link.make_command(rcc.command_t.KIND_HELLO, seq=0, session_nonce_high=high,
                                           session_nonce_low=low))
    try:
        ack = link.wait_ack(exchange, timeout_s, resend_after_s)
    finally:
        link.forget(exchange)
    if not ack.accepted:
        raise SessionRefused(f"the executive refused the hello of session {link.session_id}: {ack.reason}")
    key = derive(link.long_term_key, link.session_id, nonce,
                 from_halves(ack.session_nonce_high, ack.session_nonce_low))
    link.use_session_key(key)
    return key
