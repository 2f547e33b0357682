"""Authentication of the supervisor's commands and heartbeats (HMAC-SHA256, the `hmac` module).

Contract (the executive's side: cpp/executive/include/rcc/executive/message_auth.h):
  - A key is 32 random bytes stored as 64 hex digits and a newline in a file of mode 0600;
    `rcc keygen` creates it (never overwrites one without --force). `load_key` refuses a missing
    file, one readable or writable by group or others, one owned by another user (root's
    excepted), one in a directory group or others can write (as ssh does: they could replace
    it), and content other than 64 hex digits, with a `KeyFileError` naming the file and the fix.
  - Path rule, the same as the executive's: an explicit path, else $RCC_KEY_FILE, else
    $XDG_CONFIG_HOME/rcc/rcc.key, else ~/.config/rcc/rcc.key.
  - `sign(message, key)` sets the message's wall_utime (commands and heartbeats both have one)
    when asked, then its `mac` (the last field: the last 32 bytes of the encoding) to the HMAC of
    every byte before it, and returns the encoding. With key None the mac stays 32 zero bytes
    (an executive run with --insecure-no-auth takes it; any other rejects it).
"""

from __future__ import annotations

import hmac
import os
import stat
from pathlib import Path

MAC_BYTES = 32
ZERO_MAC = bytes(MAC_BYTES)


class KeyFileError(RuntimeError):
    """The key file is missing, too open, or not a key."""


def default_key_path() -> Path:
    explicit = os.environ.get("RCC_KEY_FILE")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CONFIG_HOME")
    if xdg:
        return Path(xdg) / "rcc" / "rcc.key"
    return Path.home() / ".config" / "rcc" / "rcc.key"


def keygen(path: str | os.PathLike | None = None, force: bool = False) -> tuple[Path, bool]:
    """Create a key file (mode 0600, atomically: O_EXCL). Returns (path, created); an existing
    file is kept unless `force`."""
    target = Path(path) if path is not None else default_key_path()
    target.parent.mkdir(parents=True, exist_ok=True, mode=0o700)
    if target.exists() and not force:
        return target, False
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    descriptor = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    try:
        os.write(descriptor, (os.urandom(32).hex() + "\n").encode())
    finally:
        os.close(descriptor)
    if force:
        os.replace(temporary, target)
    else:
        try:
            os.link(temporary, target)  # fails if another process created it meanwhile: keep theirs
        except FileExistsError:
            pass
        os.unlink(temporary)
    return target, True


def load_key(path: str | os.PathLike | None = None) -> bytes:
    target = Path(path) if path is not None else default_key_path()
    try:
        info = target.stat()
    except FileNotFoundError:
        raise KeyFileError(f"no key file at {target}: create one with `rcc keygen`") from None
    if info.st_mode & 0o077:
        raise KeyFileError(f"key file {target} has mode {stat.S_IMODE(info.st_mode):03o}: group and "
                           f"others must have no access; fix: chmod 600 {target}")
    if info.st_uid not in (os.geteuid(), 0):
        raise KeyFileError(f"key file {target} belongs to uid {info.st_uid}, not to this user nor root; "
                           f"fix: chown {os.geteuid()} {target}")
    directory = target.parent
    directory_mode = directory.stat().st_mode
    if directory_mode & 0o022:
        raise KeyFileError(f"key file {target} is in directory {directory} of mode "
                           f"{stat.S_IMODE(directory_mode):03o}: others could replace the key; "
                           f"fix: chmod go-w {directory}")
    text = target.read_text().strip()
    if len(text) != 64 or any(c not in "0123456789abcdefABCDEF" for c in text):
        raise KeyFileError(f"key file {target} is not 64 hex digits (`rcc keygen --force` writes a new one)")
    return bytes.fromhex(text)


def mac_of(key: bytes, signed_part: bytes) -> bytes:
    """HMAC-SHA-256 (the one-shot call: every received message pays it)."""
    return hmac.digest(key, signed_part, "sha256")


def sign(message, key: bytes | None, wall_utime: int | None = None) -> bytes:
    """Fill the message's mac (and wall_utime, if given) and return its encoding."""
    if wall_utime is not None:
        message.wall_utime = wall_utime
    message.mac = ZERO_MAC
    encoded = message.encode()
    if key is None:
        return encoded
    message.mac = mac_of(key, encoded[:-MAC_BYTES])
    return encoded[:-MAC_BYTES] + message.mac


def verify(encoded: bytes, key: bytes) -> bool:
    """True when the last 32 bytes are the HMAC of the bytes before them."""
    if len(encoded) <= MAC_BYTES:
        return False
    return hmac.compare_digest(mac_of(key, encoded[:-MAC_BYTES]), encoded[-MAC_BYTES:])
