#!/usr/bin/env bash
# Memcheck of a 20 s co-simulation through the packaged shared library (the ignored test
# `a_20_s_cosimulation_for_valgrind` in tests/reliability_memory.rs): fails unless valgrind
# reports no error and no definitely lost byte. Separate from scripts/test-all.sh because
# memcheck makes the run some fifty times slower.
set -euo pipefail
cd "$(dirname "$0")/.."

command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }

cargo run --release --quiet -p fmu-build -- --no-cosim
exe=$(cargo test --release --test reliability_memory --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*"' | tail -n 1 | cut -d'"' -f4)
[[ -x "$exe" ]] || { echo "test binary not found" >&2; exit 2; }

log=$(mktemp)
trap 'rm -f "$log"' EXIT
# Errors and definitely lost blocks count; what the Rust runtime keeps until exit (thread
# locals, the test harness's own state) is reachable, not lost.
status=0
valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
  --show-leak-kinds=definite --errors-for-leak-kinds=definite --track-origins=yes \
  --log-file="$log" \
  "$exe" --exact a_20_s_cosimulation_for_valgrind --ignored --test-threads=1 || status=$?
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|All heap blocks" "$log" || true
if [[ $status -ne 0 ]]; then
  echo "valgrind memcheck failed (exit $status); full report:" >&2
  cat "$log" >&2
  exit 1
fi
grep -q "ERROR SUMMARY: 0 errors" "$log"
echo "valgrind memcheck: 0 errors, 0 bytes definitely lost"
