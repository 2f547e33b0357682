#!/usr/bin/env bash
# Installs RCC into a fresh venv as a new user would, then checks what the user gets:
#   - rcc-executive's RUNPATH is relative ($ORIGIN) and `rcc-executive --help` runs,
#   - no test binary is installed, and the base install (no extras) stays small: a command that
#     needs an extra names it,
#   - `rcc ping` finds a running rcc-executive of that venv over LCM,
#   - `rcc run` (the mission, seed 7) succeeds in the base install.
# Two ways in:
#   tools/check-install.sh [LCM_URL]               a clean clone of HEAD, `pip install <clone>` with
#                                                  build isolation (the C++ compiled again, minutes);
#                                                  also checks that the clone is left untouched
#   tools/check-install.sh --wheel FILE [LCM_URL]  `pip install FILE`: the wheel `make build` made
#                                                  (build/wheel), so nothing is compiled twice
# Prints the figures (install time, venv size) as one JSON line on stdout; exits non-zero on any
# failure. LCM_URL defaults to a port of its own, 8697. Run by tests/python/test_install.py (the
# wheel; marked `install`) and by `make install-check` (the clean clone).
set -euo pipefail

repo="$(cd "$(dirname "$0")/.." && pwd)"
wheel=""
if [[ "${1:-}" == "--wheel" ]]; then
  wheel="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"
  shift 2
fi
lcm_url="${1:-udpm://239.255.76.67:8697?ttl=0}"
work="$(mktemp -d "${TMPDIR:-/tmp}/rcc-install-check.XXXXXX")"
executive_pid=""
cleanup() {
  if [[ -n "$executive_pid" ]]; then kill "$executive_pid" 2>/dev/null || true; wait "$executive_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

log() { echo "check-install: $*" >&2; }

python3 -m venv "$work/venv"
venv="$work/venv"
if [[ -n "$wheel" ]]; then
  target="$wheel"
else
  git clone --quiet --no-local "$repo" "$work/src"
  target="$work/src"
fi

log "pip install $target (as a user would)"
start=$(date +%s.%N)
"$venv/bin/python" -m pip install --quiet "$target" >"$work/pip.log" 2>&1 || { cat "$work/pip.log" >&2; exit 1; }
end=$(date +%s.%N)
install_s=$(python3 -c "print(round($end - $start, 1))")

if [[ -z "$wheel" ]]; then
  dirty="$(git -C "$work/src" status --porcelain --ignored)"
  if [[ -n "$dirty" ]]; then
    log "the install wrote into the source tree:"; echo "$dirty" >&2; exit 1
  fi
fi

runpath="$(readelf -d "$venv/bin/rcc-executive" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p')"
if [[ "$runpath" != *'$ORIGIN'* || "$runpath" == *"$work/src"* || "$runpath" == *pip-build-env* ]]; then
  log "rcc-executive's RUNPATH is not relative: '$runpath'"; exit 1
fi
if ldd "$venv/bin/rcc-executive" | grep -q "not found"; then
  log "rcc-executive has unresolved libraries:"; ldd "$venv/bin/rcc-executive" >&2; exit 1
fi

"$venv/bin/rcc-executive" --help >"$work/help.txt"
grep -q -- "--lcm-url" "$work/help.txt" || { log "rcc-executive --help lacks --lcm-url"; exit 1; }
"$venv/bin/rcc" --version >&2

# The tests must not be in the wheel's install: no GoogleTest binaries anywhere in the venv.
if find "$venv" -name "*_test" -type f -perm -u+x | grep -q .; then
  log "test binaries were installed"; exit 1
fi

# The base install has no extras: a command that needs one says which, in one line, exit 2.
set +e
"$venv/bin/rcc" view "$work" --no-viewer >"$work/view.txt" 2>&1
view_code=$?
set -e
if [[ $view_code -ne 2 ]] || ! grep -q "needs the \[viewers\] extra" "$work/view.txt"; then
  log "rcc view without the viewers extra did not name it (exit $view_code):"; cat "$work/view.txt" >&2; exit 1
fi

"$venv/bin/rcc-executive" --lcm-url "$lcm_url" >"$work/executive.log" 2>&1 &
executive_pid=$!
"$venv/bin/rcc" ping --lcm-url "$lcm_url" --timeout-s 30 --count 3 >"$work/ping.txt" \
  || { cat "$work/ping.txt" "$work/executive.log" >&2; exit 1; }
cat "$work/ping.txt" >&2
kill -TERM "$executive_pid"; wait "$executive_pid"; executive_pid=""

# The base install flies the mission: `rcc run` starts its own executive and logger.
"$venv/bin/rcc" run --lcm-url "$lcm_url" --seed 7 --runs-dir "$work/runs" >"$work/run.txt" 2>&1 \
  || { log "rcc run failed in the base install:"; cat "$work/run.txt" >&2; exit 1; }
grep -q '"outcome": "success"' "$work"/runs/*/summary.json \
  || { log "rcc run in the base install did not succeed:"; cat "$work/run.txt" >&2; exit 1; }
log "rcc run in the base install: success"

venv_mb=$(du -sm "$venv" | cut -f1)
site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
rcc_kb=$(du -sk "$site/rcc_supervisor" "$site/rcc" "$venv/bin/rcc-executive" | awk '{s += $1} END {print s}')
echo "{\"install_s\": $install_s, \"venv_mb\": $venv_mb, \"rcc_own_kb\": $rcc_kb, \"runpath\": \"$runpath\"}"
