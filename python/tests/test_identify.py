"""experiment and fit_rig against `pamkit experiment` and `pamkit fit rig`: the same logs,
the same identified rig and report; the hidden rig's parameters recovered; bad input raises
PamkitError naming what is missing."""

import numpy as np
import pytest

import pamkit
from conftest import read_csv, read_json


def hidden_rig():
    """The hidden rig of tests/common/hidden_rig.rs: every identified parameter moved 10-30 %."""
    rig = pamkit.rig("linear-axis")
    for key in ("measurement", "reference", "input"):
        rig.pop(key)
    rig["carriage_mass_kg"] *= 1.2
    rig["friction"]["viscous"] *= 1.3
    rig["friction"]["coulomb"] *= 1.2
    rig["valve"]["nominal_flow_l_per_min"] *= 0.8
    rig["valve"]["critical_pressure_ratio"] *= 1.2
    rig["gas"]["polytropic_exponent"] *= 1.1
    for term in rig["muscle"]["force_n"]["terms"]:
        term["coef"] *= 1.12
    for term in rig["muscle"]["volume_m3"]["terms"]:
        term["coef"] *= 0.85
    return rig


def test_the_chain_is_the_cli_s_and_recovers_the_hidden_rig(cli, tmp_path):
    rig = hidden_rig()
    dynamic, plan = pamkit.experiment("dynamic", rig_params=rig, duration_s=60.0, plan=True)
    static = pamkit.experiment("static", rig_params=rig)
    assert list(dynamic) == ["t_s", "x_m", "p_l_bar", "p_r_bar", "u_l_v", "u_r_v"]
    assert list(plan)[0] == "t_s" and len(plan["t_s"]) == len(dynamic["t_s"]) == 60_000
    identified, report = pamkit.fit_rig(dynamic, static_log=static)
    # The CLI on the same experiments.
    hidden = tmp_path / "hidden.json"
    hidden.write_text(__import__("json").dumps(rig))
    d, s = tmp_path / "d.csv", tmp_path / "s.csv"
    cli("experiment", "--kind", "dynamic", "--duration", "60", "--rig-file", hidden, "--log", d)
    cli("experiment", "--kind", "static", "--rig-file", hidden, "--log", s)
    cli_dynamic = read_csv(d)
    for name in dynamic:
        np.testing.assert_array_equal(dynamic[name], cli_dynamic[name], err_msg=name)
    out, rep = tmp_path / "id.json", tmp_path / "report.json"
    cli("fit", "rig", "--log", d, "--static", s, "--out", out, "--report", rep)
    assert identified == read_json(out)
    cli_report = read_json(rep)
    for r in (report, cli_report):
        for p in r["parameters"]:
            p.pop("from")
        for v in r["validation"]:
            v.pop("log")
    assert report == cli_report
    assert abs(identified["carriage_mass_kg"] / rig["carriage_mass_kg"] - 1) < 0.05
    assert abs(identified["gas"]["polytropic_exponent"] / rig["gas"]["polytropic_exponent"] - 1) < 0.03
    assert report["validation"][0]["x_fit_percent"] > 95


def test_a_fit_without_static_log_or_mass_names_both():
    dynamic = pamkit.experiment("dynamic", duration_s=20.0)
    with pytest.raises(pamkit.PamkitError, match="--mass-kg"):
        pamkit.fit_rig(dynamic)
    with pytest.raises(pamkit.PamkitError, match="no column `u_r_v`"):
        pamkit.fit_rig({k: v for k, v in dynamic.items() if k != "u_r_v"}, mass_kg=30.0)
    with pytest.raises(pamkit.PamkitError, match="experiment kind"):
        pamkit.experiment("isometric")
