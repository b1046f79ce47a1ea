#!/usr/bin/env python3
"""Independent baseline for issue 24: SysIdentPy polynomial NARX (FROLS) on pamkit's run-to-run
protocol (docs/identification-mat.md).

Protocol, as docs/identification-mat.sh runs pamkit: each of the ten runs TestkData of the 30 cm
and 10 cm MAT logs is fitted alone (input pressure_kpa = column 2, output force_n = column 1,
time_s = column 3; raw units, every sample); the model is simulated in free run on each of the
other nine runs and scored with DESIGN.md's fit% = 100 (1 - ||y - yhat|| / ||y - mean y||) on
all 29,000 samples of that run. The NARX free run starts from the first max_lag measured outputs
(as SysIdentPy's predict does) and then feeds back its own output.

Decimation q: the NARX is fitted and simulated on every q-th sample (plain subsampling, causal);
its free-run output is then linearly interpolated back onto every sample and scored against the
full-rate measurement, so every score is on the same samples as pamkit's. q = 1 is pamkit's
sampling. A score is a divergence if the output is non-finite or max |yhat| > 10 (max y - min y);
divergences are counted and left out of mean/worst/best.

Each fit runs in its own worker process (one at a time: the machine is shared) with a time
limit; a fit that exceeds it is recorded as a timeout.

Usage (from the repository root; 72 min for the default grid (32 configurations x 20 fits) on
this shared 2-core machine; a finished configuration in --out is kept, not recomputed):
  python3 -m venv /tmp/venv24 && /tmp/venv24/bin/pip install sysidentpy scipy numpy matplotlib
  /tmp/venv24/bin/python docs/identification-narx-baseline.py [--grid default|quick] [--out FILE]
"""

import argparse
import json
import multiprocessing as mp
import os
import platform
import queue
import signal
import sys
import time
import warnings

# SysIdentPy warns when n_info_values exceeds the candidate count (it then uses them all);
# scipy warns about the logs' duplicate MATLAB object names. Neither changes a result.
warnings.filterwarnings("ignore", category=UserWarning)

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy.io  # noqa: E402
import sysidentpy  # noqa: E402
from sysidentpy.basis_function import Polynomial  # noqa: E402
from sysidentpy.model_structure_selection import FROLS  # noqa: E402
from sysidentpy.parameter_estimation import LeastSquares  # noqa: E402
from sysidentpy.utils.display_results import results  # noqa: E402

DATA = "data/festo-dmsp20-static-mat"
FILES = {
    "30cm": "2022JAN19_20mm_30cm_Unkinked_Data.mat",
    "10cm": "2022FEB02_20mm_10cm_Unkinked_Data.mat",
}
RUNS = list(range(1, 11))
# Columns of TestkData, as docs/identification-mat.sh names them for pamkit:
# --columns force_n,pressure_kpa,time_s[,phase] --column input=pressure_kpa --column output=force_n
FORCE, PRESSURE, TIME = 0, 1, 2


def load(data_dir):
    """{length: {run: (pressure_kpa, force_n, dt_s)}}, dt as pamkit takes it (mean step)."""
    out = {}
    for length, name in FILES.items():
        mat = scipy.io.loadmat(os.path.join(data_dir, name))
        runs = {}
        for k in RUNS:
            a = np.asarray(mat[f"Test{k}Data"], dtype=float)
            t = a[:, TIME]
            dt = (t[-1] - t[0]) / (len(t) - 1)
            runs[k] = (a[:, PRESSURE].copy(), a[:, FORCE].copy(), dt)
        out[length] = runs
    return out


def noise_floor(data):
    """Per run: the white part of the force, sigma = sqrt(-acov_1(dy)) (white noise e adds
    -var(e) to the lag-1 autocovariance of the first difference dy; a smooth force adds a
    positive amount, so this underestimates var(e)), and the fit% of a model that reproduced the
    force exactly but for that noise: 100 (1 - sigma / rms(y - mean y)). An estimate of the
    ceiling of any model driven by the input, not a proof."""
    out = {}
    for length, runs in data.items():
        out[length] = {}
        for k, (_u, y, dt) in runs.items():
            d = np.diff(y) - np.diff(y).mean()
            sigma = float(np.sqrt(max(-np.mean(d[1:] * d[:-1]), 0.0)))
            rms = float(np.linalg.norm(y - y.mean()) / np.sqrt(len(y)))
            out[length][str(k)] = {"sigma_n": sigma, "rms_n": rms, "dt_s": dt,
                                   "ceiling_fit_percent": 100.0 * (1.0 - sigma / rms)}
    return out


def fit_percent(y, yhat):
    """DESIGN.md: 100 (1 - ||y - yhat|| / ||y - mean y||)."""
    return float(100.0 * (1.0 - np.linalg.norm(y - yhat) / np.linalg.norm(y - y.mean())))


def free_run(model, u, y, q):
    """Free-run output on every sample of a run: simulated on every q-th sample from the first
    max_lag measured (subsampled) outputs, linearly interpolated back to full rate."""
    ud, yd = u[::q].reshape(-1, 1), y[::q].reshape(-1, 1)
    with np.errstate(all="ignore"):
        yhat_d = np.asarray(model.predict(X=ud, y=yd[: model.max_lag]), dtype=float).ravel()
    if q == 1:
        return yhat_d
    idx = np.arange(len(u))
    return np.interp(idx, idx[::q][: len(yhat_d)], yhat_d)


def score(y, yhat):
    """(fit %, diverged)."""
    rng = y.max() - y.min()
    if not np.all(np.isfinite(yhat)) or np.max(np.abs(yhat)) > 10.0 * rng:
        return None, True
    return fit_percent(y, yhat), False


class FitTimeout(Exception):
    pass


def _alarm(_sig, _frame):
    raise FitTimeout()


def job(cfg, length, k, data, limit_s, out_q):
    """Worker: fit cfg on run k of length, score every run (k itself = in-sample)."""
    runs = data[length]
    u, y, _dt = runs[k]
    q = cfg["q"]
    kwargs = dict(
        ylag=cfg["ylag"],
        xlag=cfg["xlag"],
        basis_function=Polynomial(degree=cfg["degree"]),
        estimator=LeastSquares(unbiased=cfg["estimator"] == "els"),
        # NARMAX without noise terms (plain least squares, elag unused): a polynomial NARX.
        model_type=cfg.get("model_type", "NARMAX"),
    )
    if cfg["terms"] == "aic":
        kwargs.update(order_selection=True, info_criteria="aic", n_info_values=cfg["n_info"])
    else:
        kwargs.update(order_selection=False, n_terms=int(cfg["terms"]))
    rec = {"length": length, "fit_run": k}
    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(int(limit_s))
    t0 = time.perf_counter()
    try:
        model = FROLS(**kwargs)
        with np.errstate(all="ignore"):
            model.fit(X=u[::q].reshape(-1, 1), y=y[::q].reshape(-1, 1))
        signal.alarm(0)
    except FitTimeout:
        rec.update(status="timeout", fit_time_s=time.perf_counter() - t0)
        out_q.put(rec)
        return
    except Exception as e:  # noqa: BLE001 - a failed fit is a result, recorded as such
        signal.alarm(0)
        rec.update(status=f"error: {type(e).__name__}: {e}", fit_time_s=time.perf_counter() - t0)
        out_q.put(rec)
        return
    rec["fit_time_s"] = time.perf_counter() - t0
    rec["status"] = "ok"
    rec["n_terms"] = int(len(model.final_model))
    try:
        table = results(model.final_model, model.theta, model.err, model.n_terms,
                        err_precision=6, dtype="sci")
        rec["terms"] = [[str(r[0]), float(r[1]), float(r[2])] for r in table]
    except Exception as e:  # noqa: BLE001
        rec["terms"] = f"unavailable: {e}"
    t1 = time.perf_counter()
    scores = {}
    for j in RUNS:
        uj, yj, _ = runs[j]
        fp, div = score(yj, free_run(model, uj, yj, q))
        scores[str(j)] = {"fit_percent": fp, "diverged": div}
    rec["sim_time_s"] = time.perf_counter() - t1
    rec["scores"] = scores
    out_q.put(rec)


def run_job(cfg, length, k, data, limit_s):
    """One fit in its own process (fork), at most one at a time; hard kill after the limit."""
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=job, args=(cfg, length, k, data, limit_s, q))
    p.start()
    try:
        rec = q.get(timeout=limit_s + 600)  # fit limit + nine simulations
    except queue.Empty:
        rec = {"length": length, "fit_run": k, "status": "killed (no result)"}
    p.join(timeout=10)
    if p.is_alive():
        p.kill()
        p.join()
    return rec


def summarise(recs):
    """Run-to-run statistics of one config and length (fit on k, scored on the nine others)."""
    out, ins, divs, times, nterms, bad, unstable = [], [], 0, [], [], 0, 0
    for r in recs:
        if r.get("status") != "ok":
            bad += 1
            continue
        unstable += any(s["diverged"] for j, s in r["scores"].items() if int(j) != r["fit_run"])
        times.append(r["fit_time_s"])
        nterms.append(r["n_terms"])
        for j, s in r["scores"].items():
            if int(j) == r["fit_run"]:
                if s["fit_percent"] is not None:
                    ins.append(s["fit_percent"])
                continue
            if s["diverged"]:
                divs += 1
            else:
                out.append(s["fit_percent"])
    st = lambda v: (float(np.mean(v)), float(np.min(v)), float(np.max(v))) if v else (None,) * 3  # noqa: E731
    mean, worst, best = st(out)
    return {
        "scores": len(out), "divergences": divs, "failed_fits": bad,
        "fits_diverging_somewhere": unstable,
        "mean": mean, "worst": worst, "best": best,
        "in_sample_mean": st(ins)[0], "in_sample_worst": st(ins)[1],
        "fit_time_s_median": float(np.median(times)) if times else None,
        "fit_time_s_max": float(np.max(times)) if times else None,
        "n_terms_median": float(np.median(nterms)) if nterms else None,
    }


def grid(name):
    """The configurations: (q, ylag, xlag, degree, terms, estimator)."""
    base = {"n_info": 20, "estimator": "ls"}
    if name == "quick":
        return [dict(base, q=20, ylag=2, xlag=2, degree=2, terms="aic")]
    cfgs = []
    # Lags and degrees at q = 10 (17-19 ms: the pressure staircase and the holds are many
    # samples long); the number of terms by AIC over the first 20 candidates, or fixed at 10.
    for lag in (1, 2, 3, 5):
        for degree in (2, 3):
            for terms in ("aic", "10"):
                cfgs.append(dict(base, q=10, ylag=lag, xlag=lag, degree=degree, terms=terms))
    # Sampling: the issue reports that term selection stops early at fine sampling.
    for q in (1, 3, 30, 100):
        cfgs.append(dict(base, q=q, ylag=2, xlag=2, degree=3, terms="aic"))
    # Variants: longer input than output memory (the best of a one-run exploration), extended
    # least squares (SysIdentPy's unbiased estimator for output noise), full rate and 10 terms.
    cfgs.append(dict(base, q=10, ylag=1, xlag=5, degree=3, terms="5"))
    cfgs.append(dict(base, q=10, ylag=2, xlag=2, degree=3, terms="aic", estimator="els"))
    cfgs.append(dict(base, q=1, ylag=2, xlag=2, degree=3, terms="10"))
    # SysIdentPy's stable-by-construction option: NFIR (input lags only, no output feedback),
    # 10 input lags at q = 100 (0.17-0.19 s apart, 1.7-1.9 s of memory).
    for terms in ("aic", "10"):
        cfgs.append(dict(base, q=100, ylag=1, xlag=10, degree=3, terms=terms, model_type="NFIR"))
    # Full rate, where AIC keeps every candidate it is offered (the sampling rows above): fewer
    # fixed terms, other lags, and 40 candidates instead of 20.
    for terms in ("5", "15"):
        cfgs.append(dict(base, q=1, ylag=2, xlag=2, degree=3, terms=terms))
    cfgs.append(dict(base, q=1, ylag=1, xlag=1, degree=3, terms="10"))
    for lag, degree in ((1, 3), (3, 3), (5, 2)):
        cfgs.append(dict(base, q=1, ylag=lag, xlag=lag, degree=degree, terms="aic"))
    cfgs.append(dict(base, q=1, ylag=2, xlag=2, degree=3, terms="aic", n_info=40))
    return cfgs


def _round(v):
    """Floats to 6 significant digits (the scores to 0.0001 %), for a smaller file."""
    if isinstance(v, float):
        return float(f"{v:.6g}")
    if isinstance(v, dict):
        return {k: _round(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_round(x) for x in v]
    return v


def dump(report, f):
    """The results JSON: the header readable, one line per configuration."""
    head = {k: _round(v) for k, v in report.items() if k != "configs"}
    f.write(json.dumps(head, indent=1)[:-2] + ',\n "configs": [\n')
    f.write(",\n".join(json.dumps(_round(c), separators=(",", ":")) for c in report["configs"]))
    f.write("\n ]\n}\n")


def label(cfg):
    kind = cfg.get("model_type", "NARX").replace("NARMAX", "NARX")
    est = " ELS" if cfg["estimator"] == "els" else ""
    return (f"{kind}{est} q={cfg['q']} ylag={cfg['ylag']} xlag={cfg['xlag']} "
            f"deg={cfg['degree']} terms={cfg['terms']}"
            + (f" (of {cfg['n_info']})" if cfg["terms"] == "aic" and cfg["n_info"] != 20 else ""))


def table(path):
    """The markdown table of docs/identification-mat.md from the results JSON."""
    with open(path) as f:
        rep = json.load(f)
    f2 = lambda v: "-" if v is None else f"{v:.2f}"  # noqa: E731
    print("| config | 30 cm mean / worst / best | div. (models) | 10 cm mean / worst / best | div. (models) "
          "| in-sample 30 / 10 cm | fit time s (median, max) | terms |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for c in rep["configs"]:
        a, b = (summarise([r for r in c["fits"] if r["length"] == L]) for L in ("30cm", "10cm"))
        times = [r["fit_time_s"] for r in c["fits"] if "fit_time_s" in r]
        terms = [r["n_terms"] for r in c["fits"] if "n_terms" in r]
        print(f"| {label(c['config'])} | {f2(a['mean'])} / {f2(a['worst'])} / {f2(a['best'])} "
              f"| {a['divergences']} ({a['fits_diverging_somewhere']}) | {f2(b['mean'])} / {f2(b['worst'])} / {f2(b['best'])} "
              f"| {b['divergences']} ({b['fits_diverging_somewhere']}) | {f2(a['in_sample_mean'])} / {f2(b['in_sample_mean'])} "
              f"| {np.median(times):.2f}, {np.max(times):.2f} | {int(np.min(terms))}-{int(np.max(terms))} |")


def paired(rep, pairs_path):
    """On the (fit run, scored run) pairs where the NARX did not diverge: its mean against
    pamkit's dynamic model and static cubic on the same pairs (docs/identification-mat-ceiling.sh, PAIRS=FILE);
    the configurations whose run-to-run mean reaches 90 % on either log."""
    pam = {}
    with open(pairs_path) as f:
        for line in f:
            length, model, k, j, fp = line.split()
            pam[(f"{length}cm", model, int(k), int(j))] = float(fp)
    print("| config | 30 cm: pairs, NARX / dynamic / cubic mean, NARX better than dynamic | "
          "10 cm: the same |")
    print("| --- | --- | --- |")
    for c in rep["configs"]:
        means = [summarise([r for r in c["fits"] if r["length"] == L])["mean"] for L in FILES]
        if not any(m is not None and m >= 90.0 for m in means):
            continue
        cells = []
        for length in FILES:
            nx, dy, cu = [], [], []
            for r in c["fits"]:
                if r["length"] != length or r.get("status") != "ok":
                    continue
                for j, sc in r["scores"].items():
                    key = (length, "dynamic", r["fit_run"], int(j))
                    if int(j) != r["fit_run"] and not sc["diverged"] and key in pam:
                        nx.append(sc["fit_percent"])
                        dy.append(pam[key])
                        cu.append(pam[(length, "cubic", r["fit_run"], int(j))])
            if nx:
                better = sum(a > b for a, b in zip(nx, dy))
                cells.append(f"{len(nx)}, {np.mean(nx):.2f} / {np.mean(dy):.2f} / {np.mean(cu):.2f}, {better}")
            else:
                cells.append("0")
        print(f"| {label(c['config'])} | {cells[0]} | {cells[1]} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--grid", default="default", choices=["default", "quick"])
    ap.add_argument("--data", default=DATA)
    ap.add_argument("--out", default="docs/identification-narx-baseline.json")
    ap.add_argument("--limit-s", type=float, default=180.0, help="time limit per fit, s")
    ap.add_argument("--configs", default=None, help="comma list of config indices to run")
    ap.add_argument("--table", action="store_true", help="print the markdown table of --out and stop")
    ap.add_argument("--pairs", default="docs/identification-mat-pairs.txt",
                    help="with --table: pamkit's run-to-run scores per pair, for a paired table")
    args = ap.parse_args()
    if args.table:
        table(args.out)
        if os.path.exists(args.pairs):
            print()
            with open(args.out) as f:
                paired(json.load(f), args.pairs)
        return 0

    data = load(args.data)
    cfgs = grid(args.grid)
    if args.configs:
        cfgs = [cfgs[int(i)] for i in args.configs.split(",")]
    done = {}
    if os.path.exists(args.out):  # resume: keep configs already computed
        with open(args.out) as f:
            for c in json.load(f).get("configs", []):
                done[json.dumps(c["config"], sort_keys=True)] = c
    report = {
        "sysidentpy": sysidentpy.__version__, "numpy": np.__version__, "python": platform.python_version(),
        "protocol": "fit on run k alone, free run on each other run of the same log, DESIGN.md fit% on all "
                    "29000 samples (decimated output interpolated back); divergence: non-finite or "
                    "max|yhat| > 10 (max y - min y)",
        "fit_time_limit_s": args.limit_s, "noise_floor": noise_floor(data),
        "configs": list(done.values()),
    }
    print(f"sysidentpy {sysidentpy.__version__}, numpy {np.__version__}, {len(cfgs)} configs", flush=True)
    for cfg in cfgs:
        key = json.dumps(cfg, sort_keys=True)
        if key in done:
            entry = done[key]
            entry["summary"] = {length: summarise([r for r in entry["fits"] if r["length"] == length])
                                for length in FILES}
        else:
            t0 = time.perf_counter()
            recs = [run_job(cfg, length, k, data, args.limit_s) for length in FILES for k in RUNS]
            entry = {"config": cfg, "wall_s": time.perf_counter() - t0, "fits": recs,
                     "summary": {length: summarise([r for r in recs if r["length"] == length])
                                 for length in FILES}}
            report["configs"].append(entry)
            with open(args.out, "w") as f:
                dump(report, f)
        for length, s in entry["summary"].items():
            f2 = lambda v: "-" if v is None else f"{v:.2f}"  # noqa: E731
            print(f"{label(cfg)} {length}: "
                  f"mean {f2(s['mean'])} worst {f2(s['worst'])} best {f2(s['best'])} "
                  f"div {s['divergences']}/90 failed {s['failed_fits']} in-sample {f2(s['in_sample_mean'])} "
                  f"fit {f2(s['fit_time_s_median'])} s (max {f2(s['fit_time_s_max'])}) "
                  f"terms {s['n_terms_median']}", flush=True)
    with open(args.out, "w") as f:
        dump(report, f)


if __name__ == "__main__":
    sys.exit(main())
