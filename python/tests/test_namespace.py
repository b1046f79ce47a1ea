"""The package exports its API and nothing else: `dir(pamkit)` without the dunders is
`__all__` plus the extension submodule `_native` (importing names from a submodule binds it
on the package, unavoidably); no `typing` names leak."""

import pamkit


def test_dir_is_all():
    names = {n for n in dir(pamkit) if not (n.startswith("__") and n.endswith("__"))}
    assert names - {"_native"} == set(pamkit.__all__)
    for leaked in ("Any", "Mapping", "Optional"):
        assert not hasattr(pamkit, leaked)


def test_all_is_exported():
    for name in pamkit.__all__:
        assert getattr(pamkit, name) is not None
