"""Shared fixtures: the `pamkit` binary the Python results are compared with (same build
profile as the module: PAMKIT_BIN, or target/$PAMKIT_PROFILE/pamkit, default debug) and a
runner that returns its stdout."""

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("PAMKIT_BIN") or str(
        ROOT / "target" / os.environ.get("PAMKIT_PROFILE", "debug") / "pamkit"
    )
    if not os.path.exists(path):
        pytest.fail(f"the pamkit binary {path} is missing: build it (cargo build) or set PAMKIT_BIN")

    def run(*args, check=True):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True, cwd=ROOT)
        if check and done.returncode != 0:
            raise AssertionError(f"pamkit {' '.join(map(str, args))} failed: {done.stderr}")
        return done

    return run


def read_csv(path):
    """A CSV log as a dict of float64 arrays (Rust writes the shortest round-trip decimal, so
    the parse gives the same doubles back)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0])}


def read_json(path):
    with open(path) as f:
        return json.load(f)


def assert_same_log(py, cli_log, columns=None):
    """Every column bit-identical (same names, same doubles)."""
    names = columns or list(cli_log)
    if columns is None:
        assert list(py) == list(cli_log)
    for name in names:
        np.testing.assert_array_equal(py[name], cli_log[name], err_msg=name)
