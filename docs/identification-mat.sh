#!/usr/bin/env bash
# Regenerates the run-to-run table of docs/identification-mat.md and docs/identification-mat.png:
# on each MAT log (30 cm, 10 cm: ten runs each), every model is fitted on one run and scored in
# free-run simulation on each of the other nine (fit% of DESIGN.md); mean and worst of the 90
# scores per model and length; then joint fits of the odd runs scored on the even runs.
# Usage: bash docs/identification-mat.sh [path/to/pamkit]   (run from the repository root)
set -euo pipefail
PAMKIT=${1:-target/release/pamkit}
DATA=${DATA:-data/festo-dmsp20-static-mat}
OUT=$(mktemp -d)
# shellcheck source=docs/identification-mat-common.sh
source "$(dirname "$0")/identification-mat-common.sh"
MODELS=${MODELS:-"cubic aspi dynamic"}
echo "| length | model | mean fit % | worst fit % | best fit % |"
echo "| --- | --- | --- | --- | --- |"
for len in 30 10; do
  for model in $MODELS; do
    for i in $(seq 1 10); do
      for j in $(seq 1 10); do
        [ "$i" = "$j" ] && continue
        fit_pair "$len" "$model" "$i" "$j" "$OUT/$model-$len-$i-$j.json"
      done
    done
    jq -s '[.[].validation.fit_percent] | "\(add / length) \(min) \(max)"' -r "$OUT"/$model-$len-*.json |
      while read -r mean worst best; do
        printf '| %s cm | %s | %.2f | %.2f | %.2f |\n' "$len" "$model" "$mean" "$worst" "$best"
      done
  done
done
# Joint fits: the odd runs (1, 3, 5, 7, 9) fitted together, each even run scored in free run.
echo
echo "| length | model | joint fit on runs 1,3,5,7,9: mean fit % on runs 2,4,6,8,10 | worst fit % |"
echo "| --- | --- | --- | --- |"
for len in 30 10; do
  f="$DATA/${FILE[$len]}"
  logs=()
  for i in 1 3 5 7 9; do logs+=(--log "$f" --variable "Test${i}Data"); done
  for model in $MODELS; do
    for j in 2 4 6 8 10; do
      # shellcheck disable=SC2086
      "$PAMKIT" fit ${ARGS[$model]} "${logs[@]}" --columns "${COLS[$len]}" \
        --column input=pressure_kpa --column output=force_n \
        --validate "$f" --validate-variable "Test${j}Data" \
        --out "$OUT/m.json" --report "$OUT/joint-$model-$len-$j.json" > /dev/null 2>&1
    done
    jq -s '[.[].validation.fit_percent] | "\(add / length) \(min)"' -r "$OUT"/joint-$model-$len-*.json |
      while read -r mean worst; do
        printf '| %s cm | %s | %.2f | %.2f |\n' "$len" "$model" "$mean" "$worst"
      done
  done
done
# The plot: fitted on run 1 of the 30 cm log, validated on run 6 (measured, static cubic, dynamic).
"$PAMKIT" fit dynamic-hysteresis --log "$DATA/${FILE[30]}" --variable Test1Data --columns "${COLS[30]}" \
  --column input=pressure_kpa --column output=force_n --validate "$DATA/${FILE[30]}" \
  --validate-variable Test6Data --out "$OUT/m.json" --report "$OUT/r.json" \
  --plot docs/identification-mat.png > /dev/null
rm -rf "$OUT"
