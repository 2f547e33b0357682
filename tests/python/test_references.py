"""The generated references are up to date: config/rcc.schema.json, docs/config.md and
docs/messages.md are what tools/gen_references.py makes from the executive's --print-schema,
config/*.toml and lcm_types/ now (regenerate with `tools/gen_references.py`)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_generated_references_are_up_to_date():
    done = subprocess.run([sys.executable, str(REPO / "tools" / "gen_references.py"), "--check"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_every_message_type_and_channel_is_in_the_reference():
    text = (REPO / "docs" / "messages.md").read_text()
    for path in (REPO / "lcm_types").glob("*.lcm"):
        assert f"## {path.stem}" in text
    for line in (REPO / "lcm_types" / "channels.txt").read_text().splitlines():
        if line[:1].isupper():
            assert f"`{line.split()[0]}`" in text
