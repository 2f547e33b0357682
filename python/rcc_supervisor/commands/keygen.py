"""`rcc keygen`: create the HMAC-SHA256 key that authenticates commands and heartbeats.

Writes 32 random bytes as hex to the key file (mode 0600; default: $RCC_KEY_FILE, else
$XDG_CONFIG_HOME/rcc/rcc.key, else ~/.config/rcc/rcc.key). An existing key is kept unless
--force; set-up (`make`) runs this so that the executive and the supervisor share a key."""

from __future__ import annotations

import sys

from .. import auth


def main(args) -> int:
    path, created = auth.keygen(args.key_file, force=args.force)
    try:
        auth.load_key(path)
    except auth.KeyFileError as error:
        print(f"rcc keygen: {error}", file=sys.stderr)
        return 2
    print(f"rcc keygen: {'wrote a new key to' if created else 'kept the existing key at'} {path}")
    return 0
