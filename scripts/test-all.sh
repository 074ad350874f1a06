#!/usr/bin/env bash
# The whole test suite, from a fresh clone: formatting, lints, docs, the Rust tests (unit, the
# paper's behaviour, the packaged FMUs through their shared library), and the Python side (fmpy
# validation and co-simulation) in a local, git-ignored virtual environment it makes itself.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "cargo doc"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "build the FMUs (target/fmu)"
cargo run --release --quiet -p fmu-build -- --no-cosim

step "cargo test"
cargo test --workspace --release

step "Python test environment (.venv)"
if [[ ! -x .venv/bin/python ]]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt

step "fmpy validate"
.venv/bin/python tests/python/validate.py target/fmu/RehabController.fmu target/fmu/Leg2Dof.fmu \
  target/fmu/fmi3/RehabController.fmu target/fmu/fmi3/Leg2Dof.fmu

step "pytest"
.venv/bin/python -m pytest -q tests/python

step "rehab-sweep: population sweeps on Dask (sweep/, installed into .venv)"
cargo build --release --quiet -p rehab-cosim
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e sweep
.venv/bin/python -m pytest -q sweep/tests
