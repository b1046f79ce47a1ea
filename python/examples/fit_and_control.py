"""Fit, build, control: the muscle force model fitted to the Festo DMSP-20 datasheet table,
written into the linear axis's parameters, and the seed 001 cascade (NMPC outer loop, HJB
pressure loops) run on that rig; the tracking plotted if matplotlib is installed.

    python python/examples/fit_and_control.py [--duration-s 10] [--plot cascade.png]
"""

import argparse
import csv
import pathlib

import numpy as np

import pamkit

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATASHEET = ROOT / "data" / "festo-dmsp20-datasheet-force.csv"


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0])}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration-s", type=float, default=10.0)
    parser.add_argument("--plot", default="fit_and_control.png")
    args = parser.parse_args()

    # 1. The force model F = F1(dl) p - F2(dl) (seed 001 eq. 4) on the datasheet: gauge kPa,
    #    relative contraction of the 1.5 m linear-axis muscles.
    table = read_csv(DATASHEET)
    model, report = pamkit.fit(
        "force", table,
        column={"p": "pressure_kpa", "dl": "contraction"},
        pressure_reference="gauge", nominal_length_m=1.5,
    )
    print(f"force fit: {report['samples']} points, NRMSE {report['nrmse']:.4f}, "
          f"fit {report['fit_percent']:.1f} %, R^2 {report['r2']:.4f}")

    # 2. The linear axis with that force model.
    rig = pamkit.merge("linear-axis", model)

    # 3. The seed 001 cascade along the seed 001 experiment on that rig.
    summary, log = pamkit.run("linear-axis", "seed001", "nmpc-hjb",
                              duration_s=args.duration_s, rig_params=rig)
    t = summary["tracking"]
    print(f"cascade, {summary['duration_s']} s: max position error {t['position_max_abs_m'] * 1e6:.1f} um, "
          f"rms {t['position_rms_m'] * 1e6:.2f} um, max mean-pressure error "
          f"{t['mean_pressure_max_abs_bar']:.4f} bar")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot")
        return
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    ax[0].plot(log["t_s"], log["x_m"], label="x")
    ref = [c for c in log if c.startswith("x_ref")]
    if ref:
        ax[0].plot(log["t_s"], log[ref[0]], "--", label="reference")
    ax[0].set_ylabel("position, m")
    ax[0].legend()
    for c in ("p_l_bar", "p_r_bar"):
        ax[1].plot(log["t_s"], log[c], label=c)
    ax[1].set_ylabel("pressure, bar")
    ax[1].set_xlabel("time, s")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(args.plot)
    print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
