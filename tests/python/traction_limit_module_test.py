"""simulate(traction_limit=...) of the Python module: the keyword of `--traction-limit[=MARGIN]`
through the simulator's one option table (runtime/pcdgen/simulator_options.hpp). On the vertical
coin: its spec's traction.command_margin (0.95) is the default, True is margin 0.95, a number is
the margin, False is off; the summary's traction_limit says
how often it scaled, and with the option the built-in traction check's peak |F|/(μN) is at most the
margin (without it the same run exceeds that margin); out-of-range values and non-numbers are
ValueError with the command line's words.

Environment (tests/python/CMakeLists.txt): PCDGEN, PCDGEN_SOURCE_DIR. Skips (exit 77) without NumPy
or pybind11 (conftest.py).
"""

import pytest


@pytest.fixture(scope="module")
def unlimited(coin_module):
    """The coin's PBSC for 3 s without the limit: the peak |F|/(μN) it needs."""
    return coin_module.simulate(controller="pbsc", t_final=3, traction_limit=False)["summary"]


def test_off_reports_no_limit(unlimited):
    assert unlimited["traction_limit"] is None, unlimited["traction_limit"]


def test_a_margin_below_the_need_scales_and_holds(coin_module, unlimited):
    raw_peak = unlimited["traction"]["peak_ratio"]
    margin = 0.8 * raw_peak  # below what the run needs (the option must scale), above what any state needs at c = 0
    on = coin_module.simulate(controller="pbsc", t_final=3, traction_limit=margin)["summary"]
    limit = on["traction_limit"]
    assert limit is not None and limit["margin"] == margin, limit
    assert limit["scaled_samples"] > 0 and limit["least_scale"] < 1, limit
    assert limit["samples"] == on["samples"], "judged %d of %d samples" % (limit["samples"], on["samples"])
    assert limit["infeasible_samples"] == 0, limit
    assert on["traction"]["peak_ratio"] <= margin * (1 + 1e-9), \
        "peak %r above the margin %r (raw %r)" % (on["traction"]["peak_ratio"], margin, raw_peak)


def test_the_specs_margin_is_the_default(coin_module):
    default = coin_module.simulate(controller="pbsc", t_final=0.5)["summary"]["traction_limit"]
    assert default is not None and default["margin"] == 0.95, default  # systems/vertical_coin.yaml


def test_true_is_the_default_margin(coin_module):
    preset = coin_module.simulate(controller="pbsc", t_final=0.5, traction_limit=True)["summary"]["traction_limit"]
    assert preset is not None and preset["margin"] == 0.95, preset


def test_false_is_off(coin_module):
    unset = coin_module.simulate(controller="pbsc", t_final=0.5, traction_limit=False)["summary"]["traction_limit"]
    assert unset is None, unset


@pytest.mark.parametrize("bad, words", [
    (1.5, "traction_limit needs a finite number > 0 and ≤ 1, got '1.5'"),
    (0, "traction_limit needs a finite number > 0"),
    (float("nan"), "traction_limit needs a finite number"),
    ("x", "'traction_limit' takes a number"),
], ids=["above-one", "zero", "nan", "text"])
def test_bad_margins_are_refused(coin_module, bad, words):
    with pytest.raises(ValueError) as e:
        coin_module.simulate(controller="pbsc", t_final=0.5, traction_limit=bad)
    assert words in str(e.value), str(e.value)
