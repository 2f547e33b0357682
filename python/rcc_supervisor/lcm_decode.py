"""Decoding any RCC message: by its channel (lcm_types/channels.txt), else by its fingerprint; and
describing one in a line, enumerations by name (a field whose type declares constants named after
it: rover_status_t.mode 1 prints as mode=DRIVE; `kind` and `target` take command_t's)."""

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
    """The decoded message, or None if it is not an RCC message or does not decode. Bytes that do
    not open with the type's fingerprint are refused before the decoder runs (a flood's junk in a
    log costs a comparison, not a raised exception)."""
    kind = message_type(channel, data)
    if kind is None or bytes(data[:8]) != kind._get_packed_fingerprint():
        return None
    try:
        return kind.decode(data)
    except Exception:
        return None


# Constants shared across types: a result's and an ack's `kind` are command_t.KIND_*.
SHARED_ENUMS = {"kind": rcc.command_t, "target": rcc.command_t, "observe_target": rcc.command_t,
                "observe_images": rcc.command_t}
PREFIXES = {"safety_state": "SAFETY_", "reason_code": "REASON_", "observe_target": "TARGET_",
            "observe_images": "IMAGES_"}


def enum_names(message_type, field: str) -> dict[int, str]:
    """value -> constant name (without its prefix) of `field`, {} when it is not an enumeration."""
    owner = SHARED_ENUMS.get(field, message_type)
    prefix = PREFIXES.get(field, field.upper() + "_")
    return {getattr(owner, n): n.removeprefix(prefix) for n in dir(owner)
            if n.startswith(prefix) and isinstance(getattr(owner, n), int)}


def describe(message, limit: int = 110) -> str:
    """A one-line summary of a decoded message: its scalar fields, enumerations by name."""
    parts = []
    for name in message.__slots__:
        value = getattr(message, name)
        names = enum_names(type(message), name) if isinstance(value, int) and not isinstance(value, bool) else {}
        if names and value in names:
            parts.append(f"{name}={names[value]}")
        elif isinstance(value, float):
            parts.append(f"{name}={value:.4g}")
        elif isinstance(value, (int, bool, str)) and name != "utime":
            parts.append(f"{name}={value}")
        elif isinstance(value, (list, tuple)) and value and isinstance(value[0], float) and len(value) <= 3:
            parts.append(f"{name}=[{', '.join(f'{v:.3g}' for v in value)}]")
    text = " ".join(parts)
    return text if len(text) <= limit else text[: limit - 1] + "…"
