"""Per-call overhead of `pamkit.Nmpc.step` on top of the Rust solve.

The seed 001 outer loop runs in Python (targets along the experiment, the carriage advanced
by `Nmpc.advance`, as `pamkit bench nmpc`); each `step` call is timed from Python with
`time.perf_counter_ns`, and the Rust solve inside it is timed by the module (`timing()`).
The overhead is the Python-side time minus the Rust solve time: argument conversion, the
output array, the boundary. Build the module in release first:

    (cd python && maturin develop --release) && python python/bench/step_overhead.py

Prints the figures and, with --json FILE, writes them.
"""

import argparse
import json
import statistics
import time

import numpy as np

import pamkit


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=4000, help="samples per run (4000 = 20 s)")
    parser.add_argument("--runs", type=int, default=5, help="repeated runs (the best is reported)")
    parser.add_argument("--json", help="write the figures here")
    args = parser.parse_args()
    best = None
    for _ in range(args.runs):
        nmpc = pamkit.Nmpc()
        dt = nmpc.sample_time_s
        targets = [nmpc.target_at(k * dt) for k in range(args.steps)]
        x = np.array([nmpc.target_at(0.0)[0], 0.0])
        call_ns = []
        for target in targets:
            t0 = time.perf_counter_ns()
            u = nmpc.step(x, target)
            call_ns.append(time.perf_counter_ns() - t0)
            x = nmpc.advance(x, u)
        rust = nmpc.timing()
        call_us = np.array(call_ns) * 1e-3
        figures = {
            "steps": args.steps,
            "python_call_median_us": float(np.median(call_us)),
            "python_call_mean_us": float(call_us.mean()),
            "rust_solve_median_us": rust["median_us"],
            "rust_solve_mean_us": rust["mean_us"],
            "overhead_mean_us": float(call_us.mean()) - rust["mean_us"],
            "overhead_median_us": float(np.median(call_us)) - rust["median_us"],
        }
        if best is None or figures["overhead_mean_us"] < best["overhead_mean_us"]:
            best = figures
    print(
        f"Nmpc.step over {best['steps']} samples (best of {args.runs} runs): "
        f"Python call mean {best['python_call_mean_us']:.2f} us (median {best['python_call_median_us']:.2f}), "
        f"Rust solve mean {best['rust_solve_mean_us']:.2f} us (median {best['rust_solve_median_us']:.2f}); "
        f"overhead per call: mean {best['overhead_mean_us']:.2f} us, median {best['overhead_median_us']:.2f} us "
        f"(target <= 2 us)"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(best, f, indent=2)


if __name__ == "__main__":
    main()
