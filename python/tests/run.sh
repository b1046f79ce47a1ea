#!/usr/bin/env bash
# The Python suite: the virtual environment of python/tests/venv.sh (target/python-venv,
# maturin, pytest, numpy and python-control from the registry); the package built into it by
# maturin (reusing the workspace's target dir); the `pamkit` binary the tests compare with,
# same profile; then pytest. Exits non-zero on any failure.
#
# PAMKIT_PROFILE=debug (default) or release picks the build profile of both.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
profile="${PAMKIT_PROFILE:-debug}"
venv="$root/target/python-venv"

bash "$root/python/tests/venv.sh"
# shellcheck disable=SC1091
source "$venv/bin/activate"

release=()
if [ "$profile" = release ]; then
    release=(--release)
fi
# The module (extension-module feature on, set by pyproject.toml) and the CLI binary. In the
# debug profile the binary comes from the Rust suite's build (`cargo test --workspace`, a
# no-op after it): `cargo build --bin pamkit` alone resolves other features and would
# rebuild the dependency tree (see the end of python/Cargo.toml).
(cd python && maturin develop --quiet "${release[@]}")
if [ "$profile" = release ]; then
    cargo build --quiet --release --bin pamkit
else
    cargo test --workspace --no-run --quiet
fi

export PAMKIT_PROFILE="$profile"
python -m pytest -q -p no:cacheprovider --basetemp="$root/target/pytest-tmp" python/tests "$@"
