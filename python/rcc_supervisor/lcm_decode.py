"""Decoding any RCC message: by its channel (lcm_types/channels.txt), else by its fingerprint."""

from __future__ import annotations

import rcc

from . import _channels as channels

TYPES = {name: getattr(rcc, name) for name in set(channels.TYPES.values())}
BY_FINGERPRINT = {t._get_packed_fingerprint(): t for t in TYPES.values()}


def message_type(channel: str, data: bytes):
    """The generated type for a message, or None if it is not an RCC message."""
    known = channels.TYPES.get(channel)
    if known is not None:
        return TYPES[known]
    return BY_FINGERPRINT.get(bytes(data[:8]))


def decode(channel: str, data: bytes):
    """The decoded message, or None if it is not an RCC message or does not decode."""
    kind = message_type(channel, data)
    if kind is None:
        return None
    try:
        return kind.decode(data)
    except Exception:
        return None


def describe(message, limit: int = 110) -> str:
    """A one-line summary of a decoded message: its scalar fields."""
    parts = []
    for name in message.__slots__:
        value = getattr(message, name)
        if isinstance(value, float):
            parts.append(f"{name}={value:.4g}")
        elif isinstance(value, (int, bool, str)) and name != "utime":
            parts.append(f"{name}={value}")
        elif isinstance(value, (list, tuple)) and value and isinstance(value[0], float) and len(value) <= 3:
            parts.append(f"{name}=[{', '.join(f'{v:.3g}' for v in value)}]")
    text = " ".join(parts)
    return text if len(text) <= limit else text[: limit - 1] + "…"
