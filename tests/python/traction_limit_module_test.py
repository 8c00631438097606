#!/usr/bin/env python3
"""simulate(traction_limit=...) of the Python module: the keyword of `--traction-limit[=MARGIN]`
through the simulator's one option table (runtime/pcdgen/simulator_options.hpp). On the vertical
coin: True is margin 0.95, a number is the margin, False is off; the summary's traction_limit says
how often it scaled, and with the option the built-in traction check's peak |F|/(μN) is at most the
margin (without it the same run exceeds that margin); out-of-range values and non-numbers are
ValueError with the command line's words.

Environment (tests/python/CMakeLists.txt): PCDGEN, PCDGEN_SOURCE_DIR. Exit 77 (skip) without NumPy
or pybind11.
"""

import os
import shutil
import sys
import tempfile

try:
    import numpy  # noqa: F401 - the module's arrays
    import pybind11  # noqa: F401 - pcdgen.compile needs it
except ImportError as e:
    print("SKIP: %s (python3-numpy, python3-pybind11)" % e)
    sys.exit(77)

import pcdgen

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
work = tempfile.mkdtemp(prefix="pcdgen-traction-limit-test-")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


try:
    module = pcdgen.compile(os.path.join(SOURCE, "systems", "vertical_coin.yaml"), os.path.join(work, "build"))
    off = module.simulate(controller="pbsc", t_final=3)["summary"]
    check(off["traction_limit"] is None, "off: traction_limit %r" % off["traction_limit"])
    raw_peak = off["traction"]["peak_ratio"]
    margin = 0.5 * raw_peak  # below what the run needs: the option must scale
    on = module.simulate(controller="pbsc", t_final=3, traction_limit=margin)["summary"]
    limit = on["traction_limit"]
    check(limit is not None and limit["margin"] == margin, "on: traction_limit %r" % limit)
    if limit is not None:
        check(limit["scaled_samples"] > 0 and limit["least_scale"] < 1, "not scaled: %r" % limit)
        check(limit["samples"] == on["samples"], "judged %d of %d samples" % (limit["samples"], on["samples"]))
        check(limit["infeasible_samples"] == 0, "infeasible: %r" % limit)
    check(on["traction"]["peak_ratio"] <= margin * (1 + 1e-9),
          "peak %r above the margin %r (raw %r)" % (on["traction"]["peak_ratio"], margin, raw_peak))
    preset = module.simulate(controller="pbsc", t_final=0.5, traction_limit=True)["summary"]["traction_limit"]
    check(preset is not None and preset["margin"] == 0.95, "True: %r" % preset)
    unset = module.simulate(controller="pbsc", t_final=0.5, traction_limit=False)["summary"]["traction_limit"]
    check(unset is None, "False: %r" % unset)
    for bad, words in ((1.5, "traction_limit needs a finite number > 0 and ≤ 1, got '1.5'"),
                       (0, "traction_limit needs a finite number > 0"),
                       (float("nan"), "traction_limit needs a finite number"),
                       ("x", "'traction_limit' takes a number")):
        try:
            module.simulate(controller="pbsc", t_final=0.5, traction_limit=bad)
            check(False, "traction_limit=%r accepted" % (bad,))
        except ValueError as e:
            check(words in str(e), "traction_limit=%r: %s" % (bad, e))
finally:
    shutil.rmtree(work, ignore_errors=True)

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("traction_limit keyword: ok")
