"""A controller written in Python, `pamkit.run(rig, scenario, controller=callable)`: the
vectors it sees are the ones `rig(name)` names (checked against the log's columns of the same
names), it runs in the built-in controllers' loop (a Python controller replaying a built-in
run's inputs reproduces its log and summary bit for bit), a PD law in Python tracks the linear
axis, and an exception or a bad return stops the run with the log so far."""

import numpy as np
import pytest

import pamkit

from test_run import without_timing

BAR = 1e5
RIGS = [
    ("carbonell-pma", "seed000"),
    ("linear-axis", "seed001"),
    ("high-speed-axis", "seed003"),
    ("ikerlan-arm", "seed002-ramp-10deg"),
]


def logged(log, name):
    """The log's column of a vector entry's name, in the entry's (SI) units: pressures are
    logged in bar."""
    if name.endswith("_pa"):
        return log[name[: -len("_pa")] + "_bar"] * BAR
    return log[name]


@pytest.mark.parametrize("rig,scenario", RIGS)
def test_vectors_are_the_named_log_columns(rig, scenario):
    names = pamkit.rig(rig)
    seen = []
    zero = np.zeros(len(names["input"]))

    def record(t_s, measurement, reference):
        seen.append((t_s, measurement.copy(), reference.copy()))
        return zero

    summary, log = pamkit.run(rig, scenario, record, duration_s=0.02)
    assert summary["controller"] == "python"
    assert len(seen) == len(log["t_s"]) == 21
    t = np.array([s[0] for s in seen])
    m = np.array([s[1] for s in seen])
    r = np.array([s[2] for s in seen])
    np.testing.assert_array_equal(t, log["t_s"])
    assert m.shape[1] == len(names["measurement"]) and r.shape[1] == len(names["reference"])
    # Nominal plants without sensor models: the measurement is the logged state.
    for j, name in enumerate(names["measurement"]):
        np.testing.assert_allclose(m[:, j], logged(log, name), rtol=1e-14, atol=0, err_msg=name)
    # The reference: the first output is logged as `<output>_ref`; its jet's next entry is
    # its time derivative (a central difference of the logged values).
    output = names["reference"][0]
    stem, unit = output.rsplit("_", 1)
    np.testing.assert_array_equal(r[:, 0], log[f"{stem}_ref_{unit}"])
    assert names["reference"][1] == f"{output}/s"
    central = (r[2:, 0] - r[:-2, 0]) / (t[2:] - t[:-2])
    np.testing.assert_allclose(r[1:-1, 1], central, rtol=1e-4, atol=1e-9)


def test_replayed_inputs_reproduce_the_builtin_run():
    """The built-in backstepping's logged inputs, returned sample by sample by a Python
    controller, give the same log and the same summary (tracking, effort) bit for bit:
    the callback runs in the same loop, with the input applied at the same sample."""
    summary, log = pamkit.run("carbonell-pma", "seed000", "backstepping", duration_s=1.0)
    u = log["u_n"]
    ts = 1e-3

    def replay(t_s, measurement, reference):
        return u[round(t_s / ts) : round(t_s / ts) + 1]

    py_summary, py_log = pamkit.run("carbonell-pma", "seed000", replay, duration_s=1.0)
    assert list(py_log) == list(log)
    for name in log:
        np.testing.assert_array_equal(py_log[name], log[name], err_msg=name)
    assert py_summary.pop("controller") == "python" and summary.pop("controller") == "backstepping"
    assert "effort" in py_summary
    assert without_timing(py_summary) == without_timing(summary)


def test_python_pd_tracks_the_linear_axis():
    """A PD law in Python on seed 001's first move (0.155 m to 0.29 m from 2 s to 3.5 s): the
    pressure difference is `dp0 + kp e + kd e'` around the reference's mean pressure, each
    muscle's pressure held there by a proportional valve command. At rest the valves are at
    neutral, so the pressures equal their demands and the final error is exactly the PD's
    static offset, `(dp_end - dp0) / kp`, read off the logged pressures; while moving, a PD
    lags the reference by about `kd / kp` times its velocity. Hence the bounds: the final error
    is that offset, and the largest error is at most the offset plus `kd / kp` times the peak
    reference velocity."""
    kp, kd, gain = 1e8, 2e6, 1e-4  # Pa/m (1000 bar/m), Pa s/m, V/Pa (10 V/bar)
    u = np.empty(2)
    start = {}

    def pd(t_s, measurement, reference):
        x, v, p_l, p_r = measurement
        dp0 = start.setdefault("dp0", p_l - p_r)
        dp = dp0 + kp * (reference[0] - x) + kd * (reference[1] - v)
        p_mean = reference[5]
        u[0] = 5.0 + gain * (p_mean + 0.5 * dp - p_l)
        u[1] = 5.0 + gain * (p_mean - 0.5 * dp - p_r)
        return np.clip(u, 0.0, 10.0, out=u)

    summary, log = pamkit.run("linear-axis", "seed001", pd, duration_s=4.0)
    e, t = log["e_x_m"], log["t_s"]
    dp = (log["p_l_bar"] - log["p_r_bar"]) * BAR
    offset = (dp[-1] - dp[0]) / kp
    assert abs(log["v_mps"][-1]) < 1e-6, "at rest at the end"
    assert e[-1] == pytest.approx(offset, rel=1e-3)
    v_ref = np.gradient(log["x_ref_m"], t)
    assert np.abs(e).max() <= abs(offset) + kd / kp * np.abs(v_ref).max()
    assert abs(offset) < 5e-3 and log["x_m"][-1] > 0.28
    assert summary["tracking"]["position_max_abs_m"] == np.abs(e).max()
    assert summary["tracking"]["mean_pressure_max_abs_bar"] < 0.05


def test_exception_stops_the_run_with_its_type_and_the_log():
    class Boom(RuntimeError):
        pass

    for rig, scenario in [("linear-axis", "seed001"), ("carbonell-pma", "seed000")]:
        zero = np.zeros(len(pamkit.rig(rig)["input"]))

        def explode(t_s, measurement, reference):
            if round(t_s / 1e-3) == 10:
                raise Boom("sample 10")
            return zero

        with pytest.raises(Boom, match="sample 10") as e:
            pamkit.run(rig, scenario, explode, duration_s=0.1)
        log = e.value.log
        # Samples 0-9 were logged; the one that raised was not.
        np.testing.assert_array_equal(log["t_s"], np.arange(10) * 1e-3)


@pytest.mark.parametrize(
    "returned,needles",
    [
        (lambda t: np.zeros(3), ["t = 0 s", "shape [3]", "2 finite values", "u_l_v, u_r_v"]),
        (lambda t: np.zeros((2, 1)), ["shape [2, 1]", "2 finite values"]),
        (lambda t: "five volts", ["str, not an array", "2 finite values"]),
        (lambda t: [5.0, np.nan if t > 4e-3 else 5.0], ["t = 0.005 s", "entry 1 = NaN"]),
    ],
)
def test_bad_returns_name_the_sample_and_the_length(returned, needles):
    with pytest.raises(pamkit.PamkitError) as e:
        pamkit.run("linear-axis", "seed001", lambda t, m, r: returned(t), duration_s=0.1)
    for needle in needles:
        assert needle in str(e.value)
    assert len(e.value.log["t_s"]) == (5 if "0.005" in needles[0] else 0)


def test_controller_must_be_a_name_or_a_callable():
    with pytest.raises(pamkit.PamkitError, match="callable"):
        pamkit.run("linear-axis", "seed001", 3)


def test_rig_params_from_rig_round_trip():
    params = pamkit.rig("carbonell-pma")
    a = pamkit.simulate("carbonell-pma", duration_s=0.1, rig_params=params)
    b = pamkit.simulate("carbonell-pma", duration_s=0.1)
    np.testing.assert_array_equal(a["x_m"], b["x_m"])
    params["input"] = ["force"]
    with pytest.raises(pamkit.PamkitError, match="rig_params.input"):
        pamkit.simulate("carbonell-pma", duration_s=0.1, rig_params=params)
