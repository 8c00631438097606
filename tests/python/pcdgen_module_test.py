#!/usr/bin/env python3
"""The Python module (docs/python.md): analyse, generate, compile and simulate, checked against
facts it does not compute itself: the CLI simulator's CSV and summary for the same settings, the
committed generated header, the analysis report, the spec's constraint along q.

Environment (tests/python/CMakeLists.txt): PCDGEN (the built CLI), PCDGEN_SOURCE_DIR, and
PCDGEN_TEST_PREBUILT (the coin simulator fixture, so the CLI's runs copy instead of compiling).
Exit 77 (ctest's SKIP_RETURN_CODE) only when NumPy or pybind11 is missing.
"""

import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time

try:
    import numpy as np
    import pybind11  # noqa: F401 - pcdgen.compile needs it
except ImportError as e:
    print("SKIP: %s (scripts/install-deps.sh installs python3-numpy and python3-pybind11)" % e)
    sys.exit(77)

import pcdgen

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
CLI = os.environ["PCDGEN"]
COIN = os.path.join(SOURCE, "systems", "vertical_coin.yaml")
HOSTILE = os.path.join(SOURCE, "tests", "generated_code", "specs", "names", "std.yaml")
work = tempfile.mkdtemp(prefix="pcdgen-python-test-")
# A build directory whose name holds a quote, a newline and shell commands: it reaches the command
# line, the compiler and the generated file list, and must stay a name (no PWNED file appears).
build_dir = os.path.join(work, "build o'brien\n$(touch PWNED) `touch PWNED`")
failures = []
started = time.monotonic()


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def raises(kind, needle, action, what):
    try:
        action()
    except kind as e:
        check(needle in str(e), "%s: the message %r does not say %r" % (what, str(e), needle))
        return e
    except Exception as e:  # noqa: BLE001 - reported as a failure
        check(False, "%s: raised %s (%s), not %s" % (what, type(e).__name__, e, kind.__name__))
        return None
    check(False, "%s: no exception" % what)
    return None


def cli_simulate(label, controller, t_final, rate, options):
    """`pcdgen simulate` with the same settings: its CSV as columns by name, and its summary."""
    out = os.path.join(work, "cli-" + label)
    env = dict(os.environ, PCDGEN_CACHE_DIR=os.path.join(work, "cli-cache"))
    if os.environ.get("PCDGEN_TEST_PREBUILT"):
        env["CXX"] = os.path.join(SOURCE, "tests", "cli", "copying_cxx.sh")
    argv = [CLI, "simulate", COIN, "--controller", controller, "--t-final", repr(t_final), "--rate", repr(rate),
            "--no-plot", "-q", "--out", out]
    for key, value in options.items():
        argv += ["--" + key.replace("_", "-")] if value is True else ["--" + key.replace("_", "-"), repr(value)]
    subprocess.run(argv, check=True, env=env, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "vertical_coin-%s.csv" % controller), newline="") as f:
        rows = list(csv.reader(f))
    columns = {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}
    with open(os.path.join(out, "vertical_coin-%s.json" % controller)) as f:
        return columns, json.load(f)


# The hostile-name system compiles beside the coin (two cores, two compilers).
hostile = {}


def compile_hostile():
    try:
        spec = os.path.join(work, "std.yaml")
        shutil.copy(HOSTILE, spec)
        t = time.monotonic()
        hostile["module"] = pcdgen.compile(spec, build_dir)
        hostile["seconds"] = time.monotonic() - t
    except Exception as e:  # noqa: BLE001 - reported below
        hostile["error"] = e


hostile_thread = threading.Thread(target=compile_hostile)
hostile_thread.start()

# compile, and the cache: a second process finds the entry and only imports it.
t = time.monotonic()
coin = pcdgen.compile(COIN, build_dir)
cold = time.monotonic() - t
check(pcdgen.compile(COIN, build_dir) is coin, "a second compile in the process returns the loaded module")
library = coin.__file__
mtime = os.stat(library).st_mtime_ns
t = time.monotonic()
subprocess.run([sys.executable, "-c", "import pcdgen, sys; m = pcdgen.compile(sys.argv[1], sys.argv[2]); "
                "assert m.name == 'vertical_coin'", COIN, build_dir], check=True)
warm = time.monotonic() - t
check(os.stat(library).st_mtime_ns == mtime, "the second compile rebuilt the extension")
check(warm < 10, "the second compile (another process) took %.1f s" % warm)
print("compile: cold %.1f s, cached (new process) %.1f s" % (cold, warm))

# Names and defaults, against the analysis report (computed by the CLI, not the generated Model).
report = pcdgen.analyse(COIN, design=False)
check(report["system"] == coin.name == "vertical_coin", "system name")
check(coin.coordinate_names == report["coordinates"]["s"] + report["coordinates"]["r"], "coordinate names")
check(coin.input_names == report["actuation"]["inputs"], "input names")
check(dict(zip(coin.parameter_names, coin.default_parameters)) == report["parameters"], "parameters and defaults")
check(coin.n == report["dimensions"]["n"] and coin.nu == report["dimensions"]["nu_s"], "dimensions")

# generate: the files listed, and the header equals the committed generated/ one.
files = pcdgen.generate(COIN, os.path.join(work, "-gen"))
check(files == [os.path.join(work, "-gen", "vertical_coin", "vertical_coin.hpp")], "generate's files: %r" % files)
with open(files[0]) as a, open(os.path.join(SOURCE, "generated", "vertical_coin", "vertical_coin.hpp")) as b:
    check(a.read() == b.read(), "the generated header differs from generated/vertical_coin")

# simulate: shapes, the CLI's CSV and summary, the constraint along q.
rate = 100.0
expected_columns = {"t": (), "q": (coin.n,), "dq": (coin.n,), "v": (coin.nv,), "nu_s": (coin.nu,),
                    "phi_s": (), "kappa_s": (), "V_s": (), "sigma": (), "us": (coin.nu,), "ur": (coin.nr,),
                    "tau": (coin.n,), "u": (coin.ni,), "u_cmd": (coin.ni,), "omega": (coin.ni,),
                    "sliding": (), "theta_hat": (len(coin.uncertain_parameter_names),)}
check(coin.uncertain_parameter_names == ["m", "J", "Ih"], "uncertain: %s" % coin.uncertain_parameter_names)
check(coin.uncertainty_available, "the coin's Sec. IV-D structure: %s" % coin.uncertainty_note)
# The third run has the Sec. V-D effects: options passed through by keyword, as the CLI's.
realism = {"realism": True, "param_spread": 0.2, "noise_s": 1e-3, "velocity_filter": 30.0, "seed": 7}
for label, controller, t_final, options in [("pbvc", "pbvc", 8.0, {}), ("pbsc", "pbsc", 30.0, {}),
                                            ("cancellation", "cancellation", 10.0, {}),
                                            ("pbvc with realism", "pbvc", 12.0, realism)]:
    t = time.monotonic()
    run = coin.simulate(controller=controller, t_final=t_final, dt=1e-3, control_period=1 / rate, **options)
    seconds = time.monotonic() - t
    samples = math.floor(t_final * rate) + 1
    summary = run["summary"]
    check(set(run) == set(expected_columns) | {"summary"}, "%s: keys %s" % (label, sorted(run)))
    for key, shape in expected_columns.items():
        check(run[key].shape == (samples,) + shape, "%s: %s has shape %s" % (label, key, run[key].shape))
    csv_columns, cli = cli_simulate(label.replace(" ", "-"), controller, t_final, rate, options)
    check(len(csv_columns["t"]) == samples, "%s: the CLI's CSV has %d rows" % (label, len(csv_columns["t"])))
    names = coin.coordinate_names
    pairs = [("t", run["t"])] + [(c, run["q"][:, i]) for i, c in enumerate(names)]
    pairs += [("d" + c, run["dq"][:, i]) for i, c in enumerate(names)]
    pairs += [("tau_" + c, run["tau"][:, i]) for i, c in enumerate(names)]
    pairs += [("nu_s%d" % (i + 1), run["nu_s"][:, i]) for i in range(coin.nu)]
    pairs += [("us%d" % (i + 1), run["us"][:, i]) for i in range(coin.nu)]
    pairs += [("ur%d" % (i + 1), run["ur"][:, i]) for i in range(coin.nr)]
    pairs += [(k, run[k]) for k in ["phi_s", "kappa_s", "V_s", "sigma"]]
    for i, u in enumerate(coin.input_names):
        pairs += [(u, run["u"][:, i]), ("u_cmd_" + u, run["u_cmd"][:, i]), ("omega_" + u, run["omega"][:, i])]
    # Not in the CSV: the robust PBSC's term (0 here) and θ̂ (the nominal values for these controllers).
    check((run["sliding"] == 0).all(), "%s: a sliding term without the robust PBSC" % label)
    check(np.allclose(run["theta_hat"], coin.default_parameters[:3], rtol=0, atol=0), "%s: theta_hat moved" % label)
    check(len(pairs) == len(csv_columns),
          "%s: %d CSV columns, %d compared" % (label, len(csv_columns), len(pairs)))
    for name, ours in pairs:
        theirs = csv_columns[name]
        # The CSV's numbers are shortest round-trip decimals: equal bit for bit, not only close.
        check(np.array_equal(ours, theirs), "%s: column %s differs from the CLI's CSV (max %g)" % (
            label, name, np.max(np.abs(ours - theirs))))
    for key in ["converged", "t_stop", "samples", "status"]:
        check(summary[key] == cli[key], "%s: summary %s = %r, the CLI's %r" % (label, key, summary[key], cli[key]))
    print("%s: %d samples in %.3f s, t_stop = %s, equal to the CLI's CSV" % (label, samples, seconds,
                                                                            summary["t_stop"]))
    check(summary["max_constraint_residual"] < 1e-9, "%s: max_constraint_residual" % label)
    if options:  # the plant's parameters are drawn: the constraint below is the nominal coin's
        continue
    check(summary["converged"], "%s: the coin converges in %g s" % (label, t_final))
    # The spec's constraints ẋ = ρ cos θ φ̇, ẏ = ρ sin θ φ̇, along q itself (finite differences,
    # not the recorded q̇).
    rho = coin.default_parameters[coin.parameter_names.index("rho")]
    x, y, phi, theta = run["q"].T
    dx, dy, dphi = (np.gradient(c, run["t"]) for c in (x, y, phi))
    residual = np.hypot(dx - rho * np.cos(theta) * dphi, dy - rho * np.sin(theta) * dphi)
    scale = 1 + np.max(np.abs(run["dq"]))
    check(np.max(residual[1:-1]) < 2e-2 * scale, "%s: q violates the constraint (%g)" % (label, np.max(residual)))
    check(np.allclose(np.gradient(phi, run["t"])[1:-1], run["dq"][1:-1, 2], atol=2e-2 * scale),
          "%s: dq is not the derivative of q" % label)

# A run stopped by a fault: the arrays end at the fault's sample, the summary says what happened.
# (The coin starts at max |q_i| = 1 and speeds up past 1.2 within a second.)
run = coin.simulate(t_final=10.0, control_period=0.01, divergence_bound=1.2)
fault = run["summary"]["fault"]
check(fault is not None and fault["kind"] == "divergence" and fault["limit"] == 1.2, "fault: %r" % fault)
rows = run["summary"]["samples"]
check(0 < rows < 1001 and all(run[k].shape[0] == rows for k in expected_columns), "fault: %d rows" % rows)
check(fault is not None and run["t"][-1] == fault["t"] and np.array_equal(run["q"][-1], fault["q"]),
      "fault: the last row is the fault's sample")

# run.plot(): a matplotlib Figure of ϕs and κs, q by coordinate name, the applied and commanded
# inputs; without matplotlib, an ImportError that names it.
run = coin.simulate(controller="pbsc", t_final=3.0, control_period=0.01)
check(isinstance(run, dict) and type(run).__name__ == "Run", "simulate() returns %s, not a Run (a dict)" % type(run))
check(type(coin.System().simulate(t_final=0.1)).__name__ == "Run", "System().simulate() returns no Run")
try:
    import matplotlib.figure
except ImportError:
    raises(ImportError, "python3-matplotlib", run.plot, "plot() without matplotlib")
else:
    import io

    figure = run.plot()
    check(isinstance(figure, matplotlib.figure.Figure) and len(figure.axes) == 3, "plot(): %r" % figure)
    if isinstance(figure, matplotlib.figure.Figure) and len(figure.axes) == 3:
        energy, configuration, inputs = figure.axes
        check([line.get_label() for line in configuration.lines] == coin.coordinate_names,
              "plot(): the q lines are %r" % [line.get_label() for line in configuration.lines])
        check(all(np.array_equal(line.get_ydata(), run["q"][:, i]) for i, line in enumerate(configuration.lines)),
              "plot(): the q lines are not run['q']")
        check(np.array_equal(energy.lines[0].get_ydata(), run["phi_s"]) and energy.get_yscale() == "log",
              "plot(): phi_s on a log scale")
        check(len(inputs.lines) == 2 * len(coin.input_names)
              and np.array_equal(inputs.lines[1].get_ydata(), run["u_cmd"][:, 0]), "plot(): u and u_cmd")
        png = io.BytesIO()
        figure.savefig(png, format="png")
        check(png.getvalue().startswith(b"\x89PNG") and len(png.getvalue()) > 10000, "plot(): no PNG")

# Sec. IV-D from Python: the plant's uncertain parameters off by 30 %; the coin's Qsr is zero, so the
# adaptive PBVC is PBVC run for run (θ̂ stays nominal) and both differ from the exact plant's run.
adaptive = coin.simulate(controller="adaptive-pbvc", inertia_error=0.3, seed=2, t_final=8.0)
plain = coin.simulate(controller="pbvc", inertia_error=0.3, seed=2, t_final=8.0)
check(np.array_equal(adaptive["q"], plain["q"]), "the coin's adaptive PBVC is its PBVC")
check(adaptive["summary"]["inertia_error"] == 0.3 and set(adaptive["summary"]["theta_hat_final"]) == {"m", "J", "Ih"},
      "the summary's Sec. IV-D keys: %r" % adaptive["summary"]["theta_hat_final"])
check(not np.array_equal(plain["q"], coin.simulate(controller="pbvc", seed=2, t_final=8.0)["q"]),
      "the inertia error changes the plant")

# Overrides: parameters and initial state on a System, per call, and reset.
s = coin.System()
base = s.simulate(t_final=1.0)
s.parameters = {"m": 3.0}
check(s.parameters[0] == 3.0 and np.array_equal(s.parameters[1:], coin.default_parameters[1:]), "a parameter by name")
heavier = s.simulate(t_final=1.0)
check(not np.array_equal(heavier["q"], base["q"]), "a heavier coin moves the same")
check(np.array_equal(coin.simulate(t_final=1.0, parameters=s.parameters)["q"], heavier["q"]), "per-call parameters")
s.reset()
check(np.array_equal(s.simulate(t_final=1.0)["q"], base["q"]), "reset() restores the spec's parameters")
s.q0 = [0.5, 0.25, 0.0, 0.1]
check(np.array_equal(s.simulate(t_final=0.1)["q"][0], [0.5, 0.25, 0.0, 0.1]), "q0 override is the first sample")
check(np.array_equal(s.q0, [0.5, 0.25, 0.0, 0.1]) and np.array_equal(coin.default_q0, base["q"][0]), "q0 property")

# Bad input: ValueError with the problem, CliError with the spec's file, line and message.
raises(ValueError, "must have 4 entries, got 2", lambda: setattr(s, "parameters", [1.0, 2.0]), "short parameters")
raises(ValueError, "must have 4 entries, got 5", lambda: coin.simulate(parameters=[1] * 5), "long parameters")
raises(ValueError, "unknown parameter 'mass'", lambda: setattr(s, "parameters", {"mass": 1}), "unknown parameter")
raises(ValueError, "q0 must have 4 entries", lambda: setattr(s, "q0", [0, 0]), "short q0")
raises(ValueError, "controller is pbvc, pbsc, cancellation, adaptive-pbvc or robust-pbsc, not 'lqr'", lambda: coin.simulate(controller="lqr"), "controller")
raises(ValueError, "unknown keyword argument 'bogus'", lambda: coin.simulate(bogus=1), "unknown keyword")
raises(ValueError, "simulate() does not take 'csv'", lambda: coin.simulate(csv="x.csv"), "csv keyword")
raises(ValueError, "'realism' takes True or False", lambda: coin.simulate(realism=1), "realism=1")
# gain= is the command line's --gain (the same table): the PBVC's own values, read from the spec
# here, reproduce the run bit for bit, another ks changes it, and a name that is not a gain is
# refused with the command line's message under the keyword's name.
import yaml  # noqa: E402 - python3-yaml, installed by scripts/install-deps.sh
with open(COIN) as f:
    control = yaml.safe_load(f)["control"]
pbvc_ks = control.get("pbvc", {}).get("gains", {}).get("ks", control["gains"]["ks"])
spec_gains = {"ks": float(pbvc_ks), "kd": float(control["gains"]["kd"])}
check(np.array_equal(coin.simulate(t_final=1.0, gain=spec_gains)["q"], base["q"]), "gain= at the spec's values")
check(not np.array_equal(coin.simulate(t_final=1.0, gain={"ks": 2 * spec_gains["ks"]})["q"], base["q"]),
      "gain= with twice the spec's ks changes the run")
raises(ValueError, "gain: 'nope' is not a gain of vertical_coin", lambda: coin.simulate(gain={"nope": 1}), "unknown gain")
raises(ValueError, "gain kp.9: kp has entries 0 to 0", lambda: coin.simulate(gain={"kp.9": 1}), "gain entry")
raises(ValueError, "'gain' takes a dict", lambda: coin.simulate(gain=5), "gain=5")
raises(ValueError, "t_final needs a finite number > 0, got '-1'", lambda: coin.simulate(t_final=-1), "negative t_final")
# Every number keyword by the command line's rule (runtime/pcdgen/settings.hpp): NaN and ±inf are
# refused where a finite number is meant, and where the option takes no negative value, negative
# ones; NaN delta_m used to switch switching off without a word.
for keyword in ("t_final", "dt", "rate", "delta_m", "eps_v", "eps_r", "eps_dr", "separation", "noise_s", "noise_r",
                "param_spread", "velocity_filter", "coulomb", "inertia_error", "adaptation_gain", "sliding_gain",
                "sliding_layer"):
    for bad in (float("nan"), float("inf"), -float("inf")) + ((-1.0,) if keyword != "sliding_gain" else ()):
        raises(ValueError, "%s needs a" % keyword, lambda: coin.simulate(**{keyword: bad}), "%s=%r" % (keyword, bad))
raises(ValueError, "inertia_error needs a finite number ≥ 0 and < 1", lambda: coin.simulate(inertia_error=1),
       "inertia_error=1")
raises(ValueError, "samples, more than the limit of 1e+09", lambda: coin.simulate(t_final=1e300), "t_final=1e300")
raises(ValueError, "samples, more than the limit of 1e+09", lambda: coin.simulate(rate=1e300), "rate=1e300")
# A run within the sample bound whose arrays would not fit the memory bound is refused before any
# array is allocated: 1e8 samples of the coin's rows are 23 GiB.
row_bytes = 8 * (1 + 2 * coin.n + coin.nv + 2 * coin.nu + 3 + coin.nr + coin.n + 3 * coin.ni + 1
                 + len(coin.uncertain_parameter_names)) + 4
e = raises(ValueError, "GiB of arrays, more than the limit of 4 GiB", lambda: coin.simulate(t_final=1e5, dt=1e-3),
           "t_final=1e5")
check(e is None or ("samples of %d bytes" % row_bytes) in str(e), "the recording's row size: %s" % e)
raises(ValueError, "not in D(q0)", lambda: coin.simulate(dq0=[1, 0, 0, 0]), "inadmissible dq0")
with open(COIN) as f:
    text = f.read()
bad_spec = os.path.join(work, "bad coin.yaml")
lines = text.replace("phi: u_roll", "psi: u_roll").splitlines()
check(lines != text.splitlines(), "the bad spec differs from the coin's")
with open(bad_spec, "w") as f:
    f.write("\n".join(lines) + "\n")
line = next(i + 1 for i, l in enumerate(lines) if "psi: u_roll" in l)
for action, what in [(lambda: pcdgen.compile(bad_spec, build_dir), "compile"),
                     (lambda: pcdgen.analyse(bad_spec), "analyse")]:
    e = raises(pcdgen.CliError, "'psi' is not a coordinate", action, "a spec with an error (%s)" % what)
    if e is not None:
        d = e.diagnostics[0] if e.diagnostics else None
        check(e.returncode == 1 and d is not None and d.file == bad_spec and d.line == line,
              "%s: diagnostics %r, exit %s (expected %s line %d)" % (what, e.diagnostics, e.returncode, bad_spec, line))
raises(pcdgen.CliError, "cannot open the spec file", lambda: pcdgen.analyse(os.path.join(work, "none.yaml")),
       "a missing spec")
# No command line to run (PCDGEN naming nothing): the module's own error, not a bare OSError.
saved = os.environ["PCDGEN"]
os.environ["PCDGEN"] = os.path.join(work, "no-such-pcdgen")
raises(pcdgen.PcdgenError, "cannot run the pcdgen command line", lambda: pcdgen.analyse(COIN), "no binary")
os.environ["PCDGEN"] = saved

# The hostile names: system std, parameters Model, Params, ..., inputs stdin, stderr.
hostile_thread.join()
entries = sorted(os.listdir(build_dir))
check(len(entries) == 2, "two cache entries (coin, std), not %r: a rejected spec left one?" % entries)
if "error" in hostile:
    check(False, "the hostile spec does not compile: %s" % hostile["error"])
else:
    m = hostile["module"]
    check(m.name == "std" and m.coordinate_names == ["P", "G", "M", "sigma"], "hostile names: %r" % m.coordinate_names)
    check(m.input_names == ["stdin", "stderr"] and "PCDGEN_RUNTIME_VERSION" in m.parameter_names, "hostile inputs")
    run = m.simulate(controller="pbvc", t_final=0.2)
    # From rest at ϕs(q0) = 11.25 the passive loop can only lower ϕs (as hostile_names_test.sh).
    check(abs(run["phi_s"][0] - 11.25) < 1e-12 and 0 < run["phi_s"][-1] < 11.25, "hostile: phi_s %r" % run["phi_s"][-1])
    check(run["summary"]["max_constraint_residual"] < 1e-6, "hostile: constraint")
    print("hostile spec std.yaml: compiled in %.1f s, imported, simulated" % hostile["seconds"])

pwned = [os.path.join(d, f) for d, _, fs in os.walk(work) for f in fs if f == "PWNED"]
check(not pwned and not os.path.exists("PWNED"), "a command in the build directory's name ran: %r" % pwned)
shutil.rmtree(work, ignore_errors=True)
print("%s in %.1f s" % ("FAIL: %d checks" % len(failures) if failures else "PASS", time.monotonic() - started))
sys.exit(1 if failures else 0)
