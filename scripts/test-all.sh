#!/usr/bin/env bash
# The whole test suite, from a fresh clone: formatting, lints, docs, the Rust tests (unit, the
# paper's behaviour, the packaged FMUs through their shared library), valgrind memcheck of a
# co-simulation, a bounded run of each fuzz target, and the Python side (fmpy validation and
# co-simulation) in a local, git-ignored virtual environment it makes itself.
#
# FUZZ_SECONDS (default 20) is each fuzz target's run; 0 skips them. What cannot run here
# (valgrind that cannot be installed, no nightly toolchain, no cargo-fuzz) is skipped with a
# line that says so and why. Every platform's binary is built and tested: FMU_PLATFORMS, the
# developer's host-only build, is ignored here. The platform runners (wine, qemu) are installed
# when missing, and their absence fails the run. Each step's wall time is printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
unset FMU_PLATFORMS

timings=()
started=$SECONDS
current=""
step() {
  if [[ -n $current ]]; then timings+=("$((SECONDS - started)) s  $current"); fi
  current="$*"
  started=$SECONDS
  printf '\n== %s\n' "$*"
}
report() {
  if [[ -n $current ]]; then timings+=("$((SECONDS - started)) s  $current"); fi
  printf '\n== wall time per step\n'
  printf '%s\n' "${timings[@]}"
}
trap report EXIT

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "cargo doc"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "build the FMUs for every platform (target/fmu)"
cargo run --release --quiet -p fmu-build -- --no-cosim

step "platform runners: wine, qemu (scripts/platform-runners.sh)"
./scripts/platform-runners.sh

step "cargo test"
cargo test --workspace --release

step "valgrind memcheck (scripts/valgrind.sh)"
status=0
./scripts/valgrind.sh || status=$?
# 77: valgrind is missing and could not be installed; the script has said why.
if [[ $status -eq 77 ]]; then
  echo "valgrind memcheck: skipped"
elif [[ $status -ne 0 ]]; then
  exit "$status"
fi

fuzz_seconds=${FUZZ_SECONDS:-20}
step "fuzz targets (fuzz/), ${fuzz_seconds} s each"
# The targets need nightly (C variadics for the logger, the sanitizer flags). cargo-fuzz
# installs from source in one to three minutes on two cores; given more, it is skipped.
if [[ $fuzz_seconds -eq 0 ]]; then
  echo "fuzz: skipped: FUZZ_SECONDS=0"
elif ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz: skipped: no nightly toolchain (rustup toolchain install nightly)"
else
  if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "cargo-fuzz is not installed: cargo install cargo-fuzz --locked (given 180 s)"
    timeout 180 cargo install --quiet --locked cargo-fuzz ||
      echo "cargo install cargo-fuzz failed or took longer than 180 s"
  fi
  if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "fuzz: skipped: no cargo-fuzz"
  else
    # every target fuzz/Cargo.toml declares (the FMI 2.0 and FMI 3.0 call sequences, the
    # FMU-state bytes)
    for target in $(cd fuzz && cargo fuzz list); do
      # A crash, a failed check or a leak stops the run and fails the step; the input that
      # caused it is kept in fuzz/artifacts/. The default optimized build (with debug
      # assertions and AddressSanitizer): a --dev build compiles in half the time but runs
      # a tenth of the inputs.
      (cd fuzz && cargo +nightly fuzz run "$target" -- -max_total_time="$fuzz_seconds" -print_final_stats=1)
    done
  fi
fi

step "Python test environment (.venv)"
if [[ ! -x .venv/bin/python ]]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt

step "fmpy validate"
.venv/bin/python tests/python/validate.py target/fmu/RehabController.fmu target/fmu/Leg2Dof.fmu \
  target/fmu/fmi3/RehabController.fmu target/fmu/fmi3/Leg2Dof.fmu

step "OpenSim leg (examples/opensim-leg/build.sh: opensim and pythonfmu into .venv, the FMU)"
# tests/python/test_opensim_leg.py couples the controller with it in the pytest step below. If
# opensim cannot be installed here, build.sh fails naming the pip command: no skip.
./examples/opensim-leg/build.sh

step "pytest (two workers, pytest-xdist)"
# A file's tests stay on one worker (--dist loadfile), so a file's fixtures (the OpenSim runs,
# the figures' runs) are computed once; conftest.py runs the main command once for both.
.venv/bin/python -m pytest -q -n 2 --dist loadfile tests/python

step "rehab-sweep: population sweeps on Dask (sweep/, installed into .venv)"
cargo build --release --quiet -p rehab-cosim
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e sweep
.venv/bin/python -m pytest -q sweep/tests
