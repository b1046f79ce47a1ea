"""fit against `pamkit fit KIND` on the same data: the model and the report are the same
JSON objects (apart from the log's name)."""

import numpy as np
import pytest

import pamkit
from conftest import ROOT, read_csv, read_json

DATASHEET = ROOT / "data" / "festo-dmsp20-datasheet-force.csv"
BENCH = ROOT / "data" / "festo-dmsp20-static" / "dmsp20_30cm_isometric_test10.csv"


def fit_cli(cli, tmp_path, kind, log, flags, validate=None):
    out, report = tmp_path / "model.json", tmp_path / "report.json"
    extra = ["--validate", validate] if validate else []
    cli("fit", kind, "--log", log, "--out", out, "--report", report, *flags, *extra)
    return read_json(out), read_json(report)


def same_report(py, cli_report):
    """Equal but for the names of the logs (`data`/`validate` against the file names)."""
    py, cli_report = dict(py), dict(cli_report)
    for r in (py, cli_report):
        r.pop("log")
        if r.get("validation"):
            r["validation"] = {k: v for k, v in r["validation"].items() if k != "log"}
    assert py == cli_report


def test_force_datasheet_is_fit_force(cli, tmp_path):
    data = read_csv(DATASHEET)
    options = dict(column={"p": "pressure_kpa", "dl": "contraction"},
                   pressure_reference="gauge", nominal_length_m=1.5)
    model, report = pamkit.fit("force", data, **options)
    flags = ["--column", "p=pressure_kpa", "--column", "dl=contraction",
             "--pressure-reference", "gauge", "--nominal-length-m", "1.5"]
    cli_model, cli_report = fit_cli(cli, tmp_path, "force", DATASHEET, flags)
    assert model == cli_model
    same_report(report, cli_report)
    assert report["kind"] == "force" and report["fit_percent"] > 90.0


def test_aspi_with_validation_is_fit_aspi(cli, tmp_path):
    full = {k: v[::4] for k, v in read_csv(BENCH).items()}
    n = 5000
    train = {k: v[:n] for k, v in full.items()}
    check = {k: v[n:] for k, v in full.items()}
    paths = []
    for name, part in (("train", train), ("check", check)):
        path = tmp_path / f"{name}.csv"
        with open(path, "w") as f:
            f.write(",".join(part) + "\n")
            for k in range(len(part["force_n"])):
                f.write(",".join(repr(float(part[c][k])) for c in part) + "\n")
        paths.append(path)
    model, report = pamkit.fit("aspi", train, validate=check,
                               column={"input": "pressure_kpa", "output": "force_n"}, operators=3)
    flags = ["--column", "input=pressure_kpa", "--column", "output=force_n", "--operators", "3"]
    cli_model, cli_report = fit_cli(cli, tmp_path, "aspi", paths[0], flags, validate=paths[1])
    assert model == cli_model
    same_report(report, cli_report)
    assert report["validation"]["samples"] == len(check["force_n"])


def test_dynamic_hysteresis_with_knots_and_hold_out_is_the_cli_fit(cli, tmp_path):
    # Every fourth sample of the 30 cm log (7.6 ms), so that the fit stays quick.
    full = {k: v[::4] for k, v in read_csv(BENCH).items()}
    path = tmp_path / "bench.csv"
    with open(path, "w") as f:
        f.write(",".join(full) + "\n")
        for k in range(len(full["force_n"])):
            f.write(",".join(repr(float(full[c][k])) for c in full) + "\n")
    model, report = pamkit.fit(
        "dynamic-hysteresis", full, knots=4, hold_out_s=[[10.0, 12.0], [30.0, 31.0]],
        column={"input": "pressure_kpa", "output": "force_n", "t": "time_s"})
    flags = ["--column", "input=pressure_kpa", "--column", "output=force_n", "--column", "t=time_s",
             "--knots", "4", "--hold-out-s", "10:12,30:31"]
    cli_model, cli_report = fit_cli(cli, tmp_path, "dynamic-hysteresis", path, flags)
    assert model == cli_model
    same_report(report, cli_report)
    assert len(model["dynamic"]["knots"]) == 4
    held = report["solver"]["hold_out"]
    assert held["samples"] + report["samples"] == len(full["force_n"])
    assert 90.0 < held["fit_percent"] <= held["fit_percent_fitted_on_every_sample"] + 1.0


def test_pandas_like_mapping_extra_columns_ignored():
    data = read_csv(DATASHEET)
    data["comment"] = np.array(["x"] * len(data["force_n"]))  # not numeric, not read
    model, _ = pamkit.fit("force", data, column={"p": "pressure_kpa", "dl": "contraction"},
                          pressure_reference="gauge", nominal_length_m=1.5)
    assert model


@pytest.mark.parametrize(
    "kind,data,options,needle",
    [
        ("forse", {"dl_m": [0.0]}, {}, "forse"),
        ("force", {"dl_m": [0.1, 0.2], "p_bar": [2.0, 3.0]}, {}, "missing column `force_n`"),
        ("force", {"dl_m": [0.1, np.nan], "p_bar": [2.0, 3.0], "force_n": [1.0, 2.0]}, {}, "not finite"),
        ("force", {"dl_m": [[0.1]], "p_bar": [2.0], "force_n": [1.0]}, {}, "1-D"),
        ("force", {"dl_m": [0.1, 0.2], "p_bar": [2.0], "force_n": [1.0, 2.0]}, {}, "rows"),
        ("force", {"dl_m": [0.1], "p_bar": [2.0], "force_n": [1.0]}, {"f1_degre": 3}, "unknown field `f1_degre`"),
        ("hysteresis", {"input": [0.0], "output": [0.0]}, {"column": {"bogus": "x"}}, "bogus"),
    ],
)
def test_bad_fit_inputs_raise(kind, data, options, needle):
    with pytest.raises(pamkit.PamkitError, match=None) as e:
        pamkit.fit(kind, {k: np.asarray(v) for k, v in data.items()}, **options)
    assert needle in str(e.value)
    assert isinstance(e.value, ValueError)


def test_fit_error_message_is_the_cli_one(cli, tmp_path):
    path = tmp_path / "data.csv"
    path.write_text("dl_m,p_bar\n0.1,2\n")
    done = cli("fit", "force", "--log", path, "--out", tmp_path / "m.json",
               "--report", tmp_path / "r.json", check=False)
    with pytest.raises(pamkit.PamkitError) as e:
        pamkit.fit("force", {"dl_m": [0.1], "p_bar": [2.0]})
    assert done.stderr.strip() == "error: " + str(e.value).replace("data:", f"{path}:", 1)


def test_merge_is_fit_merge(cli, tmp_path):
    data = read_csv(DATASHEET)
    model, _ = pamkit.fit("force", data, column={"p": "pressure_kpa", "dl": "contraction"},
                          pressure_reference="gauge", nominal_length_m=1.5)
    path, out = tmp_path / "force.json", tmp_path / "rig.json"
    path.write_text(__import__("json").dumps(model))
    cli("fit", "merge", "--rig", "linear-axis", "--model", path, "--out", out)
    merged = pamkit.merge("linear-axis", model)
    assert merged == read_json(out)
    assert merged["muscle"]["force_n"] == model["force_n"]
    with pytest.raises(pamkit.PamkitError, match="model kind"):
        pamkit.merge("linear-axis", {"kind": "gearbox"})


def test_dynamic_hysteresis_steps_inverts_and_simulates_as_the_fit(tmp_path):
    full = {k: v[::4] for k, v in read_csv(BENCH).items()}
    model, report = pamkit.fit("dynamic-hysteresis", full, knots=4,
                               column={"input": "pressure_kpa", "output": "force_n", "t": "time_s"})
    p = np.asarray(full["pressure_kpa"])
    h = pamkit.DynamicHysteresis(model, p[0])
    free = h.simulate(p)
    # The free run scores what the report says (fit % of DESIGN.md).
    f = np.asarray(full["force_n"])
    fit = 100 * (1 - np.linalg.norm(f - free) / np.linalg.norm(f - f.mean()))
    assert fit == pytest.approx(report["fit_percent"], abs=1e-9)
    # Stepping is the free run; the inverse gives back each pressure.
    for k in range(0, 2000):
        pk, out, exact = h.inverse(free[k], 0.0, 1.2 * p.max())
        assert exact and pk == pytest.approx(p[k], abs=1e-6)
        assert h.advance(pk) == pytest.approx(free[k], abs=1e-6)
    pk, out, exact = h.inverse(1e6, 0.0, p.max())
    assert not exact and pk == p.max() and out == h.output_at(p.max())
    h.reset(p[0])
    assert h.advance(p[0]) == pytest.approx(free[0], abs=1e-9)
    with pytest.raises(pamkit.PamkitError, match="input_min"):
        h.inverse(10.0, 5.0, 1.0)
    with pytest.raises(pamkit.PamkitError, match="model"):
        pamkit.DynamicHysteresis({"dynamic": {"g": []}}, 0.0)
