"""Nmpc stepped from a Python loop reproduces `pamkit bench nmpc`'s closed-loop trajectory
(the same target along the seed 001 experiment, the same carriage integration) bit for bit."""

import json

import numpy as np
import pytest

import pamkit
from conftest import read_csv

STEPS = 600  # 3 s of the seed 001 experiment: the first moves and their settling


def test_loop_is_bench_nmpc(cli, tmp_path):
    log = tmp_path / "bench.csv"
    cli("bench", "nmpc", "--steps", STEPS, "--log", log)
    bench = read_csv(log)
    nmpc = pamkit.Nmpc()
    x = np.array([bench["x_m"][0], 0.0])
    xs, us = [], []
    for k in range(STEPS):
        u = nmpc.step(x, nmpc.target_at(k * nmpc.sample_time_s))
        xs.append(x)
        us.append(u)
        x = nmpc.advance(x, u)
    xs, us = np.array(xs), np.array(us)
    np.testing.assert_array_equal(xs[:, 0], bench["x_m"])
    np.testing.assert_array_equal(xs[:, 1], bench["v_mps"])
    np.testing.assert_array_equal(us[:, 0] * 1e-5, bench["p_l_bar"])
    np.testing.assert_array_equal(us[:, 1] * 1e-5, bench["p_r_bar"])
    # It tracks: the carriage follows the moves of the experiment.
    assert np.abs(xs[:, 0] - bench["x_ref_m"]).max() < 0.05
    t = nmpc.timing()
    assert t["samples"] == STEPS and 0 < t["median_us"] <= t["p99_us"] <= t["max_us"]
    assert nmpc.last_info()["status"]


def test_settings_are_print_settings(cli):
    printed = json.loads(cli("bench", "nmpc", "--print-settings").stdout)
    assert pamkit.Nmpc().settings() == printed
    # Settings round-trip, and a changed horizon is used.
    printed["horizon"] = 10
    assert pamkit.Nmpc(printed).settings()["horizon"] == 10


def test_partial_settings_take_the_printed_defaults(cli):
    printed = json.loads(cli("bench", "nmpc", "--print-settings", "--horizon", "20").stdout)
    assert pamkit.Nmpc({"horizon": 20}).settings() == printed
    with pytest.raises(pamkit.PamkitError, match="unknown field `horizn`"):
        pamkit.Nmpc({"horizn": 20})


def test_target_is_the_inverse_model_target():
    nmpc = pamkit.Nmpc()
    t = nmpc.target(0.1, 0.0, 0.0, 4e5, 4e5)
    assert t.shape == (5,) and t[0] == 0.1 and t[2] == 4e5
    # At rest the tail pressures hold the carriage: their mean is the mean pressure.
    assert 0.5 * (t[3] + t[4]) == pytest.approx(4e5, rel=1e-9)


@pytest.mark.parametrize(
    "state,target,needle",
    [
        ([0.1], [0.1, 0, 4e5, 4e5, 4e5], "state"),
        ([0.1, np.nan], [0.1, 0, 4e5, 4e5, 4e5], "finite"),
        ([0.1, 0.0], [0.1, 0, 4e5], "target"),
        ([0.1, 0.0], "abc", "target"),
    ],
)
def test_bad_steps_raise(state, target, needle):
    nmpc = pamkit.Nmpc()
    with pytest.raises(pamkit.PamkitError, match=needle):
        nmpc.step(np.asarray(state, dtype=float) if not isinstance(state, str) else state, target)


def test_bad_settings_raise():
    # Validated after the defaults are filled in.
    with pytest.raises(pamkit.PamkitError, match="horizon.*at least 1"):
        pamkit.Nmpc({"horizon": 0})
    s = pamkit.Nmpc().settings()
    s["horizon"] = 0
    with pytest.raises(pamkit.PamkitError, match="horizon"):
        pamkit.Nmpc(s)
