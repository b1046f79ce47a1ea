"""Per-sample cost of a Python controller callback on top of the plant.

The same scenario (seed 000 on the single muscle: the cheapest plant, so the callback's cost
is not hidden in the integration) is run twice, each run timed with `time.perf_counter`:

- with the built-in `backstepping` law (a closed form of a few dozen flops in Rust);
- with a trivial Python controller, `lambda t_s, measurement, reference: u` returning a
  preallocated array (what remains is the boundary: the arrays written in place, the call,
  the return read).

The overhead per sample is the difference of the two wall times over the samples, the cost of
the Rust law itself (well under 0.1 us) counted against the callback. The engine also times
every controller step (the summary's `solver.median_us`), which for the callback is the call
alone; both are reported. Build the module in release first:

    (cd python && maturin develop --release) && python python/bench/callback.py

Prints the figures and, with --json FILE, writes them.
"""

import argparse
import json
import time

import numpy as np

import pamkit


def timed(controller, duration_s):
    t0 = time.perf_counter()
    summary, log = pamkit.run("carbonell-pma", "seed000", controller, duration_s=duration_s)
    return time.perf_counter() - t0, summary, len(log["t_s"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="simulated s (1 kHz)")
    parser.add_argument("--runs", type=int, default=5, help="repeated runs (the best is reported)")
    parser.add_argument("--json", help="write the figures here")
    args = parser.parse_args()
    u = np.zeros(len(pamkit.rig("carbonell-pma")["input"]))

    def trivial(t_s, measurement, reference):
        return u

    builtin = min(timed("backstepping", args.duration)[0] for _ in range(args.runs))
    runs = [timed(trivial, args.duration) for _ in range(args.runs)]
    python, summary, samples = min(runs, key=lambda r: r[0])
    figures = {
        "samples": samples,
        "builtin_wall_s": builtin,
        "python_wall_s": python,
        "overhead_us_per_sample": (python - builtin) / samples * 1e6,
        "python_step_median_us": summary["solver"]["median_us"],
        "python_step_p99_us": summary["solver"]["p99_us"],
    }
    print(
        f"seed000 on carbonell-pma, {samples} samples (best of {args.runs} runs): built-in "
        f"backstepping {builtin:.3f} s, trivial Python controller {python:.3f} s; overhead "
        f"{figures['overhead_us_per_sample']:.2f} us per sample (target <= 5 us); the Python "
        f"step as the engine times it: median {figures['python_step_median_us']:.2f} us, "
        f"p99 {figures['python_step_p99_us']:.2f} us"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)


if __name__ == "__main__":
    main()
