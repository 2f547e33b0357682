"""The house rules a reader relies on, checked on the tracked tree:
  - history belongs to git: no issue or work-session numbers, no "former" defaults and nothing
    that things "used" to be in code, config or tests (the words of the check are built from
    parts so that this file passes its own check; a protocol's session ids do not match);
  - no file over 500 lines outside generated references and pinned data;
  - no function over 80 lines in the executive (cpp/executive), measured brace to brace.
The dependency rule on include lines is ctest's include_rules (tests/cpp/include_rules.cmake).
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


# -- sizes -------------------------------------------------------------------------------------------
# Generated references and pinned data, not code anyone writes.
GENERATED = ("config/rcc.schema.json", "docs/config.md", "docs/messages.md", "python/rcc_supervisor/_core.pyi")
DATA = ("tests/golden/", "tests/fuzz/corpus/")
MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 80


def test_no_file_over_500_lines_outside_generated_code_and_data():
    long = []
    for path in tracked("."):
        name = path.relative_to(ROOT).as_posix()
        if name in GENERATED or name.startswith(DATA) or path.suffix in (".png", ".lcmlog", ".gif"):
            continue
        lines = path.read_bytes().count(b"\n")
        if lines > MAX_FILE_LINES:
            long.append(f"{name}: {lines} lines")
    assert not long, f"files over {MAX_FILE_LINES} lines (split them by concept):\n" + "\n".join(long)


def _code_only(text: str) -> str:
    """C++ text with comments, string and character literals blanked (newlines kept)."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.DOTALL)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def function_lengths(text: str) -> list[tuple[str, int, int]]:
    """(head, first line, lines) of every function body defined at namespace or class scope."""
    code = _code_only(text)
    found, stack, head_start = [], [], 0
    i = 0
    while i < len(code):
        c = code[i]
        if c in ";}":
            head_start = i + 1
        if c == "{":
            head = code[head_start:i]
            container = re.search(r"\b(namespace|class|struct|union|enum)\b[^()]*$", head) or "=" in head.split(")")[-1]
            if container or ")" not in head:
                stack.append("container")
                head_start = i + 1
                i += 1
                continue
            depth, j = 1, i + 1
            while j < len(code) and depth:
                depth += {"{": 1, "}": -1}.get(code[j], 0)
                j += 1
            first = code.count("\n", 0, i) + 1
            names = re.findall(r"([\w:~]+)\s*\(", head)
            found.append((names[0] if names else head.strip()[-60:], first, code.count("\n", i, j) + 1))
            i, head_start = j, j
            continue
        if c == "}" and stack:
            stack.pop()
        i += 1
    return found


def test_function_lengths_are_measured_from_brace_to_brace():
    text = "namespace a {\nint f(int x) {\n  if (x) {\n    return 1;\n  }\n  return 0;\n}\nstruct S { void g() { } };\n}\n"
    assert [(line, n) for _, line, n in function_lengths(text)] == [(2, 6), (8, 1)]


def test_no_function_over_80_lines_in_the_executive():
    long = []
    for path in tracked("cpp/executive"):
        for head, line, lines in function_lengths(path.read_text()):
            if lines > MAX_FUNCTION_LINES:
                long.append(f"{path.relative_to(ROOT)}:{line}: {lines} lines: {head}")
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines (make them a sequence of named steps):\n" + "\n".join(long)
