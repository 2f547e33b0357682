"""The house rules a reader relies on, checked on the tracked tree:
  - history belongs to git: no issue or work-session numbers, no "former" defaults and nothing
    that things "used" to be in code, config or tests (the words of the check are built from
    parts so that this file passes its own check; a protocol's session ids do not match);
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HISTORY = re.compile(r"\b(" + "|".join(("session [1-9]", "issue [0-9]+", "former" + " default", "used to" + " be"))
                     + r")\b", re.IGNORECASE)


def tracked(*folders: str) -> list[Path]:
    listed = subprocess.run(["git", "ls-files", "--", *folders], cwd=ROOT, capture_output=True, text=True,
                            check=True).stdout.split()
    return [ROOT / name for name in listed if (ROOT / name).is_file()]


def test_no_history_words_in_code_config_or_tests():
    found = []
    for path in tracked("cpp", "python", "tests", "config"):
        if "tests/fuzz/corpus" in path.as_posix():
            continue  # raw fuzzer inputs
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if HISTORY.search(line):
                found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not found, "history words (the story belongs in git log):\n" + "\n".join(found)
