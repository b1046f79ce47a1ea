"""rigs, rig, simulate and run against the command line on the same input."""

import json

import numpy as np
import pytest

import pamkit
from conftest import ROOT, assert_same_log, read_csv, read_json

# Wall-clock figures of a run differ between any two runs; every other field must match.
TIMING = {"deadline_misses", "median_us", "p99_us", "max_us", "min_us", "mean_us", "real_time_factor", "wall_s"}


def without_timing(value):
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


def test_rigs_are_the_cli_list(cli):
    lines = cli("rigs").stdout.splitlines()
    names = [line.split()[0] for line in lines[: lines.index("")]]
    assert pamkit.rigs() == names


# The keys `rig` adds to the parameters: the names of a Python controller's vectors.
VECTORS = ("measurement", "reference", "input")


def parameters(rig):
    """The parameters alone (as a rig file holds them)."""
    return {k: v for k, v in rig.items() if k not in VECTORS}


@pytest.mark.parametrize("name", ["carbonell-pma", "linear-axis", "high-speed-axis", "ikerlan-arm"])
def test_rig_is_rig_show(cli, name):
    rig = pamkit.rig(name)
    assert parameters(rig) == json.loads(cli("rig", "show", name).stdout)
    assert all(isinstance(rig[k], list) and rig[k] for k in VECTORS)


@pytest.mark.parametrize("name", ["carbonell-pma", "linear-axis"])
def test_simulate_step_is_sim(cli, tmp_path, name):
    py = pamkit.simulate(name, "step", duration_s=1.0)
    log = tmp_path / "log.csv"
    cli("sim", "--rig", name, "--input", "step", "--duration", 1.0, "--log", log)
    assert_same_log(py, read_csv(log))


def test_simulate_array_is_sim_with_input_file(cli, tmp_path):
    rng = np.random.default_rng(18)
    u = 5.0 + 0.5 * rng.standard_normal((300, 2))
    ts = 1e-3
    table = tmp_path / "u.csv"
    with open(table, "w") as f:
        f.write("t_s,u_l_v,u_r_v\n")
        for k, row in enumerate(u):
            f.write(f"{k * ts!r},{float(row[0])!r},{float(row[1])!r}\n")
    py = pamkit.simulate("linear-axis", u, duration_s=0.3, sample_time_s=ts)
    log = tmp_path / "log.csv"
    cli("sim", "--rig", "linear-axis", "--input", table, "--duration", 0.3, "--log", log)
    assert_same_log(py, read_csv(log))


def test_simulate_with_rig_params(cli, tmp_path):
    params = pamkit.rig("carbonell-pma")
    params["mass_kg"] *= 2.0
    path = tmp_path / "rig.json"
    path.write_text(json.dumps(parameters(params)))
    py = pamkit.simulate("carbonell-pma", "sine", duration_s=0.5, rig_params=params)
    log = tmp_path / "log.csv"
    cli("sim", "--rig", "carbonell-pma", "--rig-file", path, "--input", "sine", "--duration", 0.5, "--log", log)
    assert_same_log(py, read_csv(log))


@pytest.mark.parametrize(
    "rig,scenario,controller,duration,faults",
    [
        # The cascade's setup (the pressure-loop table) dominates: one linear-axis run.
        ("linear-axis", "seed001-mismatch", "nmpc-hjb", 1.0, ["spike@0.5"]),
        ("carbonell-pma", "seed000", "backstepping", 2.0, []),
        ("high-speed-axis", "seed003", "backstepping", 0.5, []),
    ],
)
def test_run_is_sim_scenario(cli, tmp_path, rig, scenario, controller, duration, faults):
    summary, log = pamkit.run(rig, scenario, controller, duration_s=duration, faults=faults)
    s, l = tmp_path / "summary.json", tmp_path / "log.csv"
    flags = [a for f in faults for a in ("--fault", f)]
    cli("sim", "--rig", rig, "--scenario", scenario, "--controller", controller,
        "--duration", duration, "--summary", s, "--log", l, *flags)
    assert without_timing(summary) == without_timing(read_json(s))
    assert summary["solver"].keys() == read_json(s)["solver"].keys()
    cli_log = read_csv(l)
    assert list(log) == list(cli_log)
    # The outer solver's wall time per sample (`outer_solve_us`) differs between any two runs.
    assert_same_log(log, cli_log, columns=[c for c in cli_log if not c.endswith("_us")])


def test_plant_params_run_the_controller_of_rig_params_on_another_plant(cli, tmp_path):
    rig = pamkit.rig("high-speed-axis")
    heavy = {k: v for k, v in rig.items() if k not in ("measurement", "reference", "input")}
    heavy["carriage_mass_kg"] = 6.5
    alone, _ = pamkit.run("high-speed-axis", "seed003", "adaptive-backstepping-aspi")
    on_heavy, _ = pamkit.run(
        "high-speed-axis", "seed003", "adaptive-backstepping-aspi", plant_params=heavy
    )
    assert on_heavy["tracking"] != alone["tracking"]
    # The same as `pamkit sim --plant-file`.
    path = tmp_path / "heavy.json"
    path.write_text(json.dumps(heavy))
    summary = tmp_path / "s.json"
    cli(
        "sim", "--rig", "high-speed-axis", "--scenario", "seed003", "--controller",
        "adaptive-backstepping-aspi", "--plant-file", path, "--summary", summary,
    )
    assert read_json(summary)["tracking"] == on_heavy["tracking"]
