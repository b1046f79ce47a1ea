"""synth_hjb and Law: degree 1 against python-control's `care`/`lqr` (an independent Riccati
solver) on seeded random stabilisable systems; higher degrees against `pamkit synth hjb` and
`pamkit eval` on the same system file."""

import json

import control
import numpy as np
import pytest

import pamkit
from conftest import read_json


def poly(n, terms):
    """Polynomial JSON (DESIGN.md) from {exponent tuple: coefficient}."""
    return {"nvars": n, "terms": [{"exp": list(e), "coef": float(c)} for e, c in terms.items() if c != 0.0]}


def linear_system(a, b, q, r):
    n, m = b.shape
    unit = [tuple(int(i == j) for i in range(n)) for j in range(n)]
    zero = (0,) * n
    return {
        "n": n,
        "m": m,
        "f": [poly(n, {unit[j]: a[i, j] for j in range(n)}) for i in range(n)],
        "g": [[poly(n, {zero: b[i, k]}) for k in range(m)] for i in range(n)],
        "q": q.tolist(),
        "r": r.tolist(),
    }


def random_system(rng, n, m):
    """A random (A, B) (stabilisable with probability one), Q > 0 and R > 0."""
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((n, n))
    d = rng.standard_normal((m, m))
    return a, b, c @ c.T + 0.1 * np.eye(n), d @ d.T + 0.5 * np.eye(m)


@pytest.mark.parametrize("seed,n,m", [(1, 1, 1), (2, 2, 1), (3, 3, 2), (4, 4, 1), (5, 4, 3), (6, 5, 2)])
def test_degree_one_is_lqr(seed, n, m):
    rng = np.random.default_rng(seed)
    a, b, q, r = random_system(rng, n, m)
    assert np.linalg.matrix_rank(control.ctrb(a, b)) == n
    law = pamkit.synth_hjb(linear_system(a, b, q, r), 1)
    k, p, _ = control.lqr(a, b, q, r)
    x_care, _, k_care = control.care(a, b, q, r)
    np.testing.assert_allclose(k, k_care, rtol=1e-10)
    for _ in range(5):
        x = rng.standard_normal(n)
        u, v = law.eval(x)
        # u = -K x, V = 1/2 x' P x for J = 1/2 int (x'Qx + u'Ru) dt (DESIGN.md).
        np.testing.assert_allclose(u, -k @ x, rtol=1e-8, atol=1e-10 * np.abs(k @ x).max())
        assert v == pytest.approx(0.5 * x @ p @ x, rel=1e-8)


def test_law_json_round_trip_and_cli(cli, tmp_path):
    # A nonlinear system: x0' = x1, x1' = -x0 + x0^3 / 3 - x1 + u.
    system = {
        "n": 2, "m": 1,
        "f": [poly(2, {(0, 1): 1.0}), poly(2, {(1, 0): -1.0, (3, 0): 1.0 / 3.0, (0, 1): -1.0})],
        "g": [[poly(2, {})], [poly(2, {(0, 0): 1.0})]],
        "q": [[1.0, 0.0], [0.0, 1.0]], "r": [[1.0]],
    }
    path = tmp_path / "system.json"
    path.write_text(json.dumps(system))
    law = pamkit.synth_hjb(system, 3)
    out = tmp_path / "law.json"
    cli("synth", "hjb", "--system", path, "--degree", 3, "--out", out)
    assert law.to_json() == read_json(out)
    again = pamkit.Law.from_json(law.to_json())
    x = np.array([0.2, -0.1])
    u, v = law.eval(x)
    lines = cli("eval", out, "--x", "0.2,-0.1").stdout.splitlines()
    assert lines[0] == "u = [" + ", ".join(repr(float(c)) for c in u) + "]"
    assert float(lines[1].split("=")[1]) == v
    assert again.eval(x)[1] == v
    assert (law.nstates, law.ninputs, law.degree) == (2, 1, 3)


def test_bad_systems_raise():
    with pytest.raises(pamkit.PamkitError, match="system"):
        pamkit.synth_hjb({"n": 2, "m": 1, "f": [], "g": [], "q": [], "r": []}, 1)
    with pytest.raises(pamkit.PamkitError, match="unknown field|bogus"):
        pamkit.synth_hjb({"n": 1, "m": 1, "bogus": 1}, 1)
    with pytest.raises(pamkit.PamkitError, match="NaN|JSON"):
        pamkit.synth_hjb({"n": 1, "m": 1, "q": [[float("nan")]]}, 1)
    law = pamkit.synth_hjb(linear_system(np.eye(1), np.eye(1), np.eye(1), np.eye(1)), 1)
    with pytest.raises(pamkit.PamkitError, match="x"):
        law.eval([1.0, 2.0])
    with pytest.raises(pamkit.PamkitError, match="finite"):
        law.eval([np.nan])
