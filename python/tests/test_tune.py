"""`tune` against `pamkit tune --out F` on the same request: the same tuned file, every
number identical; `run(..., tuned=...)` runs the tuned controller (its figures are the tune's
at the optimum); `tunables` is `pamkit tune --list`'s table; bad input raises PamkitError."""

import pytest

import pamkit
from conftest import read_json


def test_tune_is_the_cli_tuned_file_and_run_applies_it(cli, tmp_path):
    py = pamkit.tune("seed000", "sliding-mode-sat", budget=24, seed=5, objective="max-tv=2900")
    path = tmp_path / "tuned.json"
    cli(
        "tune", "--scenario", "seed000", "--controller", "sliding-mode-sat", "--budget", 24,
        "--seed", 5, "--objective", "max-tv=2900", "--out", path,
    )
    assert py == read_json(path)
    assert py["budget"]["candidates_evaluated"] == 24 - 24 % py["budget"]["particles"]
    assert py["at_optimum"]["cost"] <= py["at_default"]["cost"]
    summary, log = pamkit.run("carbonell-pma", "seed000", "sliding-mode-sat", tuned=py)
    untuned, _ = pamkit.run("carbonell-pma", "seed000", "sliding-mode-sat")
    # The tuned controller is another law than the default one: its input differs.
    assert summary["effort"]["input_hf_rms"] != untuned["effort"]["input_hf_rms"]
    assert summary["effort"]["input_hf_rms"] == pytest.approx(
        py["at_optimum"]["figures"]["input_hf_rms"], rel=1e-12
    )


def test_tunables_are_the_declared_ones():
    names = [p["name"] for p in pamkit.tunables("high-speed-axis", "backstepping")]
    # The non-adaptive cascade has no adaptation ratio.
    assert names == [
        "outer_pole_per_s",
        "cubic_error_m",
        "inner_pole_per_s",
        "estimator_bandwidth_radps",
    ]


def test_bad_tunes_name_what_is_wrong():
    with pytest.raises(pamkit.PamkitError, match="nothing to tune"):
        pamkit.tune("seed002-ramp-40deg-0kg-linear", "hinf", budget=4)
    with pytest.raises(pamkit.PamkitError, match="no tunable kq"):
        pamkit.tune("seed000", "backstepping", budget=4, bounds={"kq": (1.0, 2.0)})
    with pytest.raises(pamkit.PamkitError, match="tuned for backstepping"):
        pamkit.run("carbonell-pma", "seed000", "sliding-mode", tuned={"controller": "backstepping", "parameters": {}})
