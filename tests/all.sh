#!/usr/bin/env bash
# Every test suite of pamkit, in one command (README's test command; `.ci/run` calls it):
#   1. Rust: `cargo test --workspace` (unit, integration and doc tests of every crate);
#   2. Python: python/tests/run.sh (the PyO3 package built into target/python-venv, pytest);
#   3. C: ffi/tests/run.sh (the C ABI and the C99 export compiled with the system `cc`).
# Needs the Rust toolchain, python3 with venv and pip (PyPI reachable), and `cc`.
set -euo pipefail
cd "$(dirname "$0")/.."
suite() {
  local start=$SECONDS
  "$@"
  echo "tests/all.sh: $* passed in $((SECONDS - start)) s" >&2
}
suite cargo test --workspace
suite bash python/tests/run.sh
suite bash ffi/tests/run.sh
