#!/usr/bin/env bash
# Regenerates the tables and plots of docs/identify-then-control.md into
# docs/identify-then-control/: hidden linear axes (every identified parameter moved 10-30 %
# from the embedded rig), each identified from `pamkit experiment` logs with `pamkit fit rig`,
# then the seed001-mismatch cascade run on it designed three ways.
# Usage: bash docs/identify-then-control.sh [path/to/pamkit]   (from the repository root;
# 25 s on 2 cores with the release binary; needs python3 for the tables).
set -euo pipefail
PAMKIT=${1:-target/release/pamkit}
OUT=docs/identify-then-control
LOGS=target/identify-then-control  # the logs (about 6 MB each), not committed
mkdir -p "$OUT" "$LOGS"
run() { # run NAME ARGS...: stdout into $OUT/NAME.md, the command first
  local name=$1
  shift
  { echo "\$ pamkit $*"; echo; "$PAMKIT" "$@"; } > "$OUT/$name.md" 2> "$LOGS/$name.err"
  echo "wrote $OUT/$name.md" >&2
}

# The hidden rigs: A and B by hand (B moves every parameter the other way), C-F drawn.
"$PAMKIT" rig show linear-axis > "$LOGS/default.json"
python3 - "$LOGS/default.json" "$OUT" <<'PY'
import json, random, sys
base = json.load(open(sys.argv[1]))
# mass, viscous, coulomb, valve flow, critical ratio, polytropic exponent, force, volume
rigs = {"a": [1.2, 1.3, 1.2, 0.8, 1.2, 1.1, 1.12, 0.85],
        "b": [0.8, 0.7, 0.75, 1.25, 0.8, 0.92, 0.9, 1.2]}
rng = random.Random(29)
for name in "cdef":
    f = [rng.choice([-1, 1]) * rng.uniform(0.1, 0.3) for _ in range(8)]
    f[5] = rng.choice([-1, 1]) * rng.uniform(0.05, 0.1)  # n stays inside 1.13-1.39
    rigs[name] = [1 + x for x in f]
for name, f in rigs.items():
    d = json.loads(json.dumps(base))
    d["carriage_mass_kg"] *= f[0]
    d["friction"]["viscous"] *= f[1]
    d["friction"]["coulomb"] *= f[2]
    d["valve"]["nominal_flow_l_per_min"] *= f[3]
    d["valve"]["critical_pressure_ratio"] *= f[4]
    d["gas"]["polytropic_exponent"] *= f[5]
    for t in d["muscle"]["force_n"]["terms"]:
        t["coef"] *= f[6]
    for t in d["muscle"]["volume_m3"]["terms"]:
        t["coef"] *= f[7]
    json.dump(d, open(f"{sys.argv[2]}/hidden-{name}.json", "w"), indent=1)
    json.dump(f, open(f"{sys.argv[2]}/hidden-{name}-factors.json", "w"))
PY

for r in a b c d e f; do
  run experiment-static-$r experiment --kind static --rig-file "$OUT/hidden-$r.json" \
    --log "$LOGS/static-$r.csv"
  run experiment-dynamic-$r experiment --kind dynamic --rig-file "$OUT/hidden-$r.json" \
    --log "$LOGS/dynamic-$r.csv"
  plot=()
  if [ $r = a ]; then plot=(--plot "$OUT/free-run-a.png"); fi
  run fit-rig-$r fit rig --log "$LOGS/dynamic-$r.csv" --static "$LOGS/static-$r.csv" \
    --out "$OUT/identified-$r.json" --report "$OUT/report-$r.json" "${plot[@]}"
  for model in true identified default; do
    case $model in
      true) file=(--rig-file "$OUT/hidden-$r.json") ;;
      identified) file=(--rig-file "$OUT/identified-$r.json") ;;
      default) file=() ;;
    esac
    "$PAMKIT" sim --rig linear-axis "${file[@]}" --plant-file "$OUT/hidden-$r.json" \
      --scenario seed001-mismatch --controller nmpc-hjb --log "$LOGS/run.csv" \
      --summary "$OUT/cascade-$r-$model.json" > /dev/null 2>&1
  done
done
# Rig A without the static log, the carriage weighed.
run fit-rig-a-no-static fit rig --log "$LOGS/dynamic-a.csv" --mass-kg 36 \
  --out "$OUT/identified-a-no-static.json" --report "$OUT/report-a-no-static.json"
"$PAMKIT" sim --rig linear-axis --rig-file "$OUT/identified-a-no-static.json" \
  --plant-file "$OUT/hidden-a.json" --scenario seed001-mismatch --controller nmpc-hjb \
  --log "$LOGS/run.csv" --summary "$OUT/cascade-a-no-static.json" > /dev/null 2>&1
# The experiment's plan, for a real rig.
"$PAMKIT" experiment --kind dynamic --log "$LOGS/d.csv" --plan "$LOGS/plan.csv" > /dev/null
head -3 "$LOGS/plan.csv" > "$OUT/plan-head.csv"
run bench-fit-rig bench fit-rig --runs 10

python3 - "$OUT" <<'PY' > "$OUT/tables.md"
import json, sys
out = sys.argv[1]
load = lambda n: json.load(open(f"{out}/{n}"))
fields = [("carriage mass", "kg", lambda d: d["carriage_mass_kg"]),
          ("viscous friction", "N s/m", lambda d: d["friction"]["viscous"]),
          ("Coulomb friction", "N", lambda d: d["friction"]["coulomb"]),
          ("valve nominal flow", "l/min", lambda d: d["valve"]["nominal_flow_l_per_min"]),
          ("valve critical ratio", "1", lambda d: d["valve"]["critical_pressure_ratio"]),
          ("polytropic exponent", "1", lambda d: d["gas"]["polytropic_exponent"])]
print("**Rig A, identified against the truth** (`report-a.json`, `identified-a.json`):\n")
print("| parameter | unit | embedded default | hidden rig A | identified | error | standard error |")
print("|---|---|---|---|---|---|---|")
default, truth, ident = load("hidden-a.json"), load("hidden-a.json"), load("identified-a.json")
factors = load("hidden-a-factors.json")
rep = {p["name"]: p for p in load("report-a.json")["parameters"]}
names = ["carriage_mass_kg", "friction.viscous", "friction.coulomb",
         "valve.nominal_flow_l_per_min", "valve.critical_pressure_ratio", "gas.polytropic_exponent"]
order = [0, 1, 2, 3, 4, 5]
for (label, unit, get), name, i in zip(fields, names, order):
    t, v = get(truth), get(ident)
    print(f"| {label} | {unit} | {t / factors[i]:.4g} | {t:.4g} | {v:.4g} | {100 * (v - t) / t:+.2f} % | {rep[name]['std_error']:.3g} |")
print("\n**Every hidden rig**: the identified parameters' errors, the force's largest error over the workspace (contraction 0.02-0.29 m, 0-6 bar) and the free run's fit % (`report-*.json`):\n")
print("| rig | mass | viscous | Coulomb | valve flow | critical ratio | exponent | force (max over workspace, % of range) | free-run fit x / p_l / p_r |")
print("|---|---|---|---|---|---|---|---|---|")
def force(poly, dl, p):
    return max(0.0, sum(t["coef"] * dl ** t["exp"][0] * p ** t["exp"][1] for t in poly["terms"]))
worst_of = {}
for r in "abcdef":
    t, v = load(f"hidden-{r}.json"), load(f"identified-{r}.json")
    for (label, _, get) in fields:
        worst_of[label] = max(worst_of.get(label, 0.0), abs(get(v) - get(t)) / get(t))
    errs = [f"{100 * (get(v) - get(t)) / get(t):+.1f} %" for _, _, get in fields]
    worst = top = 0.0
    for a in range(28):
        for b in range(25):
            dl, p = 0.02 + 0.01 * a, 0.25e5 * b
            ft, fi = force(t["muscle"]["force_n"], dl, p), force(v["muscle"]["force_n"], dl, p)
            worst, top = max(worst, abs(ft - fi)), max(top, ft)
    val = load(f"report-{r}.json")["validation"][0]
    worst_of["force"] = max(worst_of.get("force", 0.0), worst / top)
    worst_of["free run"] = min(worst_of.get("free run", 100.0), val["x_fit_percent"], val["p_l_fit_percent"], val["p_r_fit_percent"])
    print(f"| {r.upper()} | " + " | ".join(errs) +
          f" | {100 * worst / top:.2f} % | {val['x_fit_percent']:.1f} / {val['p_l_fit_percent']:.1f} / {val['p_r_fit_percent']:.1f} % |")
print("\n**The seed001-mismatch cascade** (`nmpc-hjb`, 80 s) run on each hidden rig (`--plant-file`), designed on the truth, on the identified rig and on the embedded default (`cascade-*.json`):\n")
print("| rig | designed on | max error moving | RMS error | valve HF RMS (worst) | saturated | identified / true |")
print("|---|---|---|---|---|---|---|")
for r in "abcdef":
    true_moving = load(f"cascade-{r}-true.json")["phases"]["max_error_moving_m"]
    for model, label in [("true", "the hidden rig (truth)"), ("identified", "the identified rig"), ("default", "the embedded default")]:
        s = load(f"cascade-{r}-{model}.json")
        ph, ef = s["phases"], s["effort"]
        ratio = f"{ph['max_error_moving_m'] / true_moving:.3f}" if model == "identified" else ""
        print(f"| {r.upper()} | {label} | {1e3 * ph['max_error_moving_m']:.4f} mm | {1e3 * ph['rms_error_m']:.4f} mm | {ef['input_hf_rms']:.4f} V | {100 * ef['saturated_fraction']:.2f} % | {ratio} |")
s = load("cascade-a-no-static.json")
ph, ef = s["phases"], s["effort"]
print(f"| A | identified without the static log (--mass-kg 36) | {1e3 * ph['max_error_moving_m']:.4f} mm | {1e3 * ph['rms_error_m']:.4f} mm | {ef['input_hf_rms']:.4f} V | {100 * ef['saturated_fraction']:.2f} % | {ph['max_error_moving_m'] / load('cascade-a-true.json')['phases']['max_error_moving_m']:.3f} |")
print("\n**Against issue 29's targets**, the worst of the six rigs:\n")
print("| parameter | target | worst | met |")
print("|---|---|---|---|")
for label, key, target in [("carriage mass", "carriage mass", 0.05), ("polytropic exponent", "polytropic exponent", 0.03),
                           ("valve nominal flow", "valve nominal flow", 0.05), ("viscous friction", "viscous friction", 0.2),
                           ("muscle force, % of its range", "force", 0.03)]:
    w = worst_of[key]
    print(f"| {label} | {100 * target:.0f} % | {100 * w:.2f} % | {'yes' if w <= target else 'no'} |")
fr = worst_of["free run"]
print(f"| free-run fit, every channel | >= 95 % | {fr:.1f} % | {'yes' if fr >= 95 else 'no'} |")
print("\n**The cascade targets** (designed on the identified rig, run on the hidden one): moving error within 1.25 x the true rig's design and 1 mm, valve HF RMS <= 0.1 V, no saturation, no worse than the embedded default's design:\n")
print("| rig | identified / true | <= 1 mm | HF RMS <= 0.1 V | no saturation | no worse than default |")
print("|---|---|---|---|---|---|")
yes = lambda b: "yes" if b else "no"
for r in "abcdef":
    t, i, d = (load(f"cascade-{r}-{m}.json") for m in ("true", "identified", "default"))
    mt, md = (x["phases"]["max_error_moving_m"] for x in (t, d))
    mi = i["phases"]["max_error_moving_m"]
    print(f"| {r.upper()} | {yes(mi <= 1.25 * mt)} ({mi / mt:.3f}) | {yes(mi <= 1e-3)} | {yes(i['effort']['input_hf_rms'] <= 0.1)} ({i['effort']['input_hf_rms']:.4f} V) | {yes(i['effort']['saturated_fraction'] == 0)} | {yes(mi <= md)} ({1e3 * mi:.4f} against {1e3 * md:.4f} mm) |")
PY
# The tables into the page, between its markers.
python3 - docs/identify-then-control.md "$OUT/tables.md" <<'PY'
import sys
page, tables = sys.argv[1], open(sys.argv[2]).read()
text = open(page).read()
head, rest = text.split("<!-- tables begin -->\n", 1)
_, tail = rest.split("<!-- tables end -->", 1)
open(page, "w").write(head + "<!-- tables begin -->\n" + tables + "<!-- tables end -->" + tail)
PY
echo "wrote $OUT/tables.md and its tables into docs/identify-then-control.md" >&2
