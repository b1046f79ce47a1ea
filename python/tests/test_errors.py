"""Bad inputs raise PamkitError (a ValueError) naming the problem, with the command line's
message; a panic in Rust surfaces as PamkitError; long calls release the GIL."""

import threading

import numpy as np
import pytest

import pamkit
from pamkit import _native


def test_is_value_error():
    assert issubclass(pamkit.PamkitError, ValueError)


@pytest.mark.parametrize(
    "call,needle",
    [
        (lambda: pamkit.rig("linear-axle"), "linear-axle"),
        (lambda: pamkit.simulate("linear-axis", "square"), "square"),
        (lambda: pamkit.simulate("linear-axis", np.zeros((10, 3))), "(samples, 2)"),
        (lambda: pamkit.simulate("linear-axis", np.zeros(10)), "(samples, 2)"),
        (lambda: pamkit.simulate("linear-axis", np.full((10, 2), np.nan)), "finite"),
        (lambda: pamkit.simulate("linear-axis", "step", duration_s=-1.0), "duration"),
        (lambda: pamkit.simulate("linear-axis", rig_params={"bogus": 1}), "bogus"),
        (lambda: pamkit.run("linear-axis", "seed000", "nmpc-hjb"), "seed000"),
        (lambda: pamkit.run("linear-axis", "seed001", "pid"), "pid"),
        (lambda: pamkit.run("linear-axis", "seed01", "nmpc-hjb"), "seed01"),
        (lambda: pamkit.run("linear-axis", "seed001", "nmpc-hjb", faults=["melt@1"]), "melt"),
        (lambda: pamkit.run("carbonell-pma", "seed000", "backstepping", faults=["spike@1"]), "fault"),
    ],
)
def test_bad_inputs_raise(call, needle):
    with pytest.raises(pamkit.PamkitError) as e:
        call()
    assert needle in str(e.value)


def test_same_message_as_cli(cli):
    done = cli("sim", "--rig", "linear-axis", "--scenario", "seed000", "--controller", "nmpc-hjb",
               check=False)
    with pytest.raises(pamkit.PamkitError) as e:
        pamkit.run("linear-axis", "seed000", "nmpc-hjb")
    assert done.returncode != 0 and done.stderr.strip() == f"error: {e.value}"


def test_panic_becomes_pamkit_error():
    with pytest.raises(pamkit.PamkitError, match="internal error.*boundary test"):
        _native._panic_for_test()


def test_long_calls_release_the_gil():
    done = threading.Event()

    def work():
        pamkit.simulate("linear-axis", "step", duration_s=3.0)
        done.set()

    thread = threading.Thread(target=work)
    count = 0
    thread.start()
    while not done.is_set():
        count += 1
    thread.join()
    # Holding the GIL the simulation would starve this loop; released, it runs throughout.
    assert count > 10000
