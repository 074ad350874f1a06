#!/usr/bin/env bash
# Memcheck of a 20 s co-simulation through the packaged shared library (the ignored test
# `a_20_s_cosimulation_for_valgrind` in tests/reliability_memory.rs): fails unless valgrind
# reports no error and no definitely lost byte. scripts/test-all.sh runs it; the co-simulation
# is an ignored test of its own because memcheck makes it some fifty times slower.
#
# Without valgrind it installs it where it can (as root, with apt-get); where it cannot it says
# so and exits 77, which scripts/test-all.sh reports as skipped. A run that takes longer than
# VALGRIND_TIMEOUT seconds (default 600; it takes about a minute) fails: a hang is an error.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v valgrind >/dev/null; then
  if [[ $(id -u) -eq 0 ]] && command -v apt-get >/dev/null; then
    echo "valgrind is not installed: installing it with apt-get"
    apt-get update -qq >/dev/null &&
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq valgrind >/dev/null ||
      echo "apt-get could not install valgrind" >&2
  fi
  if ! command -v valgrind >/dev/null; then
    why="not root or no apt-get"
    [[ $(id -u) -eq 0 ]] && command -v apt-get >/dev/null && why="apt-get failed"
    echo "valgrind memcheck: skipped: valgrind is not installed and could not be ($why)" >&2
    exit 77
  fi
fi

cargo run --release --quiet -p fmu-build -- --no-cosim
# The test binary by its target's name: the build also lists other executables (the crate's
# binaries), in an order that is not fixed.
exe=$(cargo test --release -p rehab-fmu --test reliability_memory --no-run --message-format=json 2>/dev/null |
  python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") \
            and m.get("target", {}).get("name") == "reliability_memory":
        print(m["executable"])
' | tail -n 1)
[[ -x "$exe" ]] || { echo "test binary not found" >&2; exit 2; }

log=$(mktemp)
out=$(mktemp)
trap 'rm -f "$log" "$out"' EXIT
# Errors and definitely lost blocks count; what the Rust runtime keeps until exit (thread
# locals, the test harness's own state) is reachable, not lost.
status=0
timeout --kill-after=10 "${VALGRIND_TIMEOUT:-600}" \
  valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
  --show-leak-kinds=definite --errors-for-leak-kinds=definite --track-origins=yes \
  --log-file="$log" \
  "$exe" --exact a_20_s_cosimulation_for_valgrind --ignored --test-threads=1 >"$out" 2>&1 ||
  status=$?
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|All heap blocks" "$log" || true
if [[ $status -eq 124 || $status -eq 137 ]]; then
  echo "valgrind memcheck: timed out after ${VALGRIND_TIMEOUT:-600} s" >&2
  exit 1
fi
if [[ $status -ne 0 ]]; then
  echo "valgrind memcheck failed (exit $status); the test's output and the full report:" >&2
  cat "$out" "$log" >&2
  exit 1
fi
# A renamed test would match no name and pass having run nothing.
grep -q "test result: ok. 1 passed" "$out" || {
  echo "valgrind memcheck: the co-simulation test did not run:" >&2
  cat "$out" >&2
  exit 1
}
grep -q "ERROR SUMMARY: 0 errors" "$log"
echo "valgrind memcheck: 0 errors, 0 bytes definitely lost"
