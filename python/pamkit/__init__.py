"""pamkit from Python: the pamkit Rust core (rigs, scenario runs, fits, HJB synthesis and the
seed 001 NMPC) as a NumPy-native module.

Every function calls the Rust library (``pamkit._native``, built with PyO3 and maturin); the
numbers are those of the ``pamkit`` command line on the same input. Bad input raises
``PamkitError`` (a ``ValueError``) with the command line's message. See docs/python.md; the
types are in ``__init__.pyi``.
"""

from . import _native
from ._native import Law, Nmpc, PamkitError, compare, merge, rig, rigs, run, simulate, synth_hjb

__all__ = [
    "Law",
    "Nmpc",
    "PamkitError",
    "compare",
    "fit",
    "merge",
    "rig",
    "rigs",
    "run",
    "simulate",
    "synth_hjb",
]


def _flags(options) -> list:
    """The keyword options of ``fit`` as the command line's flags of ``pamkit fit KIND``:
    ``f1_degree=3`` is ``--f1-degree 3``, ``free_weights=True`` is ``--free-weights``, a list
    is comma separated, ``column={"input": "pressure_kpa"}`` is ``--column input=pressure_kpa``.
    The Rust side parses them with the command line's own definitions (and names a wrong one).
    """
    flags = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if key == "column" and hasattr(value, "items"):
            for role, name in value.items():
                flags += [flag, f"{role}={name}"]
        elif value is True:
            flags.append(flag)
        elif value is False or value is None:
            continue
        elif isinstance(value, (list, tuple)):
            flags += [flag, ",".join(repr(v) if isinstance(v, float) else str(v) for v in value)]
        else:
            flags += [flag, repr(value) if isinstance(value, float) else str(value)]
    return flags


def fit(kind, data, validate=None, **options):
    """Fits a model class (``force``, ``volume``, ``hysteresis``, ``aspi``,
    ``dynamic-hysteresis``, ``pma``, ``pressure``) to ``data``, a mapping of the kind's
    default column names to 1-D arrays (a pandas DataFrame works); returns ``(model,
    report)`` as ``pamkit fit KIND --out --report`` writes them. ``validate`` scores the fit on
    other data with the same columns; ``options`` are the kind's command-line options."""
    return _native.fit(kind, data, validate, _flags(options))
