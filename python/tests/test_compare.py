"""`compare` against `pamkit compare --scenario S --json F` on the same scenario: the same
comparison object (scenario, rows of controller and metrics), every number identical."""

import pytest

import pamkit
from conftest import read_json


def test_compare_is_the_cli_json(cli, tmp_path):
    # Past seed 000's 5 s transient, so that every tracking metric has a window.
    py = pamkit.compare("seed000", duration_s=6.0)
    path = tmp_path / "compare.json"
    cli("compare", "--scenario", "seed000", "--duration", 6.0, "--json", path)
    assert py == read_json(path)
    assert [r["controller"] for r in py["rows"]] == [
        "backstepping",
        "backstepping-high-gain",
        "sliding-mode",
        "sliding-mode-sat",
        "gain-scheduling",
    ]


def test_compare_names_a_bad_scenario():
    with pytest.raises(pamkit.PamkitError, match="seed00x"):
        pamkit.compare("seed00x")
