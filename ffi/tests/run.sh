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
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "== build (cargo, dev profile)"
# The Rust suite's own build command (a no-op after it): `cargo build -p pamkit-ffi` alone
# resolves the dependencies' features without the dev-dependencies and would rebuild the
# tree (about 150 s; see the end of python/Cargo.toml). Cargo's artifact messages say where
# the C libraries and the CLI are.
cargo test --workspace --no-run --quiet --message-format=json-render-diagnostics \
    >"$work/artifacts.json"
artifact() { # PATTERN: the first artifact path ending in PATTERN
    grep -o "\"[^\"]*$1\"" "$work/artifacts.json" | head -n 1 | tr -d '"'
}
shared=$(artifact '/libpamkit_ffi\.so')
static=$(artifact '/libpamkit_ffi\.a')
pamkit=$(artifact '/pamkit')
for file in "$shared" "$static" "$pamkit"; do
    [ -n "$file" ] && [ -f "$file" ] || { echo "C suite: an artifact is missing ($file)" >&2; exit 1; }
done
lib_dir=$(dirname "$shared")
cflags=(-std=c99 -Wall -Wextra -Werror -pedantic -I"$root/ffi/include" -I"$root/ffi/examples")
link=(-L"$lib_dir" -lpamkit_ffi -Wl,-rpath,"$lib_dir" -lm)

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
cc "${cflags[@]}" ffi/tests/c/bad_input.c -o "$work/bad_input" "$static" \
    -lm -lpthread -ldl
"$work/bad_input" "$work/controller.json"

echo "== C suite passed in $(( $(date +%s) - started )) s"
