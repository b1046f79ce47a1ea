#!/usr/bin/env bash
# The step benchmark of the C ABI (not part of the C suite: it needs a release build):
# the mean time of one controller step through the C ABI (examples/step_bench.c, cc -O2)
# and in Rust (examples/step_bench.rs), both closed around the exported seed001 plant over
# the same samples; prints both and their difference.
#   bash ffi/tests/bench.sh [SECONDS] [REPEATS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
seconds="${1:-10}"
repeats="${2:-5}"
target="${CARGO_TARGET_DIR:-$root/target}/release"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cargo build --quiet --release -p pamkit --bin pamkit -p pamkit-ffi --lib --example step_bench
"$target/pamkit" export --scenario seed001 --controller nmpc-hjb --out "$work/controller.json" >/dev/null
cc -std=c99 -O2 -Wall -Wextra -Werror -pedantic -Iffi/include -Iffi/examples ffi/examples/step_bench.c \
    -o "$work/step_bench" -L"$target" -lpamkit_ffi -Wl,-rpath,"$target"
rust=$("$target/examples/step_bench" "$work/controller.json" "$seconds" "$repeats")
c=$("$work/step_bench" "$work/controller.json" "$seconds" "$repeats")
echo "$rust"
echo "$c"
awk -v r="$(echo "$rust" | awk '{print $3}')" -v c="$(echo "$c" | awk '{print $3}')" \
    'BEGIN { printf "C - Rust: %+.4f us per step\n", c - r }'
