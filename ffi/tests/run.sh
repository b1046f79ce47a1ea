#!/usr/bin/env bash
# The C suite of pamkit's C ABI (ffi/): builds the library and the CLI with cargo (dev
# profile: it reuses the Rust suite's build in the workspace target dir), then compiles with
# the system `cc` (C99, -Wall -Wextra -Werror -pedantic) and runs:
#   1. examples/closed_loop.c on the exported seed001 configuration (80 s at 1 ms) against
#      `pamkit sim --scenario seed001 --controller nmpc-hjb` (equal to 1e-9 m);
#   2. tests/c/export_agrees.c: the C99 export of a law and a pressure table against the
#      Rust evaluation at 10,000 seeded random points (1e-12 relative);
#   3. tests/c/bad_input.c: bad JSON, wrong lengths, NaN measurements give the documented
#      codes and messages (linked against the static library, so both are exercised).
# Exits non-zero on the first failure. Usage: bash ffi/tests/run.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
started=$(date +%s)
target="${CARGO_TARGET_DIR:-$root/target}/debug"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "== build (cargo, dev profile)"
# Two builds: a target filter such as `--bin pamkit` applies to every package given, so one
# command with both would build no library of pamkit-ffi.
cargo build --quiet -p pamkit --bin pamkit
cargo build --quiet -p pamkit-ffi --lib
pamkit="$target/pamkit"
cflags=(-std=c99 -Wall -Wextra -Werror -pedantic -I"$root/ffi/include" -I"$root/ffi/examples")
link=(-L"$target" -lpamkit_ffi -Wl,-rpath,"$target" -lm)

echo "== 1. closed_loop.c against pamkit sim (seed001, nmpc-hjb)"
"$pamkit" export --scenario seed001 --controller nmpc-hjb --out "$work/controller.json"
"$pamkit" sim --scenario seed001 --controller nmpc-hjb --summary "$work/sim.json" >/dev/null
cc "${cflags[@]}" ffi/examples/closed_loop.c -o "$work/closed_loop" "${link[@]}"
"$work/closed_loop" "$work/controller.json" "$work/sim.json"

echo "== 2. C99 export of a law and a table against the Rust evaluation"
"$pamkit" synth hjb --system ffi/tests/data/system.json --degree 3 --out "$work/law.json" >/dev/null
"$pamkit" synth pressure-table --grid 41x21 --out "$work/table.json" >/dev/null
"$pamkit" export c --law "$work/law.json" --out "$work/test_law.c" >/dev/null
"$pamkit" export c --table "$work/table.json" --out "$work/test_table.c" >/dev/null
cc "${cflags[@]}" -I"$work" ffi/tests/c/export_agrees.c "$work/test_law.c" \
    "$work/test_table.c" -o "$work/export_agrees" "${link[@]}"
"$work/export_agrees" "$work/law.json" "$work/table.json"

echo "== 3. bad input (static library)"
cc "${cflags[@]}" ffi/tests/c/bad_input.c -o "$work/bad_input" "$target/libpamkit_ffi.a" \
    -lm -lpthread -ldl
"$work/bad_input" "$work/controller.json"

echo "== C suite passed in $(( $(date +%s) - started )) s"
