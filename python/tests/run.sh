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
cargo_profile=()
if [ "$profile" = release ]; then
    release=(--release)
    cargo_profile=(--release)
fi
# The module (extension-module feature on, set by pyproject.toml) and the CLI binary.
(cd python && maturin develop --quiet "${release[@]}")
cargo build --quiet --bin pamkit "${cargo_profile[@]}"

export PAMKIT_PROFILE="$profile"
python -m pytest -q -p no:cacheprovider --basetemp="$root/target/pytest-tmp" python/tests "$@"
