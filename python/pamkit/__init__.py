"""pamkit from Python: the pamkit Rust core (rigs, scenario runs, fits, HJB synthesis and the
seed 001 NMPC) as a NumPy-native module.

Every function calls the Rust library (``pamkit._native``, built with PyO3 and maturin); the
numbers are those of the ``pamkit`` command line on the same input. Bad input raises
``PamkitError`` (a ``ValueError``) with the command line's message. See docs/python.md; the
types are in ``__init__.pyi``.
"""

from . import _native
from ._native import (
    DynamicHysteresis,
    Law,
    Nmpc,
    PamkitError,
    compare,
    experiment,
    fit_rig,
    merge,
    rig,
    rigs,
    run,
    simulate,
    synth_hjb,
    tunables,
    tune,
)

__all__ = [
    "DynamicHysteresis",
    "Law",
    "Nmpc",
    "PamkitError",
    "compare",
    "experiment",
    "fit",
    "fit_rig",
    "merge",
    "rig",
    "rigs",
    "run",
    "simulate",
    "synth_hjb",
    "tunables",
    "tune",
]


def fit(kind, data, validate=None, **options):
    """Fits a model class (``force``, ``volume``, ``hysteresis``, ``aspi``,
    ``dynamic-hysteresis``, ``pma``, ``pressure``) to ``data``, a mapping of the kind's
    default column names to 1-D arrays (a pandas DataFrame works); returns ``(model,
    report)`` as ``pamkit fit KIND --out --report`` writes them. ``validate`` scores the fit on
    other data with the same columns. ``options`` are the fields of the Rust ``FitOptions``
    (the kind's command-line options with ``_`` for ``-``: ``f1_degree=3``,
    ``free_weights=True``, ``thresholds=[0.0, 50.0]``, ``column={"input": "pressure_kpa"}``);
    they go to Rust as a dict through serde, so an option left out takes its documented
    default and an unknown one raises ``PamkitError`` naming it."""
    return _native.fit(kind, data, validate, options)
