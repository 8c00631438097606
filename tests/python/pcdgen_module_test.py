"""The Python module (docs/python.md): analyse, generate, compile and simulate, checked against
facts it does not compute itself: the CLI simulator's CSV and summary for the same settings, the
committed generated header, the analysis report, the spec's constraint along q.

Environment (tests/python/CMakeLists.txt): PCDGEN (the built CLI), PCDGEN_SOURCE_DIR, and
PCDGEN_TEST_PREBUILT (the coin simulator fixture, so the CLI's runs copy instead of compiling).
Skips only when NumPy or pybind11 is missing.
"""

import csv
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import threading
import time

import pytest

np = pytest.importorskip("numpy", reason="scripts/install-deps.sh installs python3-numpy")
pytest.importorskip("pybind11", reason="scripts/install-deps.sh installs python3-pybind11")

import pcdgen  # noqa: E402

RATE = 100.0
REALISM = {"realism": True, "param_spread": 0.2, "noise_s": 1e-3, "velocity_filter": 30.0, "seed": 7}


def raises(kind, needle):
    """pytest.raises whose message must contain `needle` literally."""
    return pytest.raises(kind, match=re.escape(needle))


@pytest.fixture(scope="session")
def hostile(source_dir, build_dir, tmp_path_factory):
    """The hostile-name system (system std, parameters Model, Params, …, inputs stdin, stderr),
    compiled beside the coin into the same build directory (two cores, two compilers): a thread
    started before the coin's compile, joined by the test that uses it."""
    result = {}
    spec = str(tmp_path_factory.mktemp("hostile") / "std.yaml")
    shutil.copy(os.path.join(source_dir, "tests", "generated_code", "specs", "names", "std.yaml"), spec)

    def compile_hostile():
        try:
            t = time.monotonic()
            result["module"] = pcdgen.compile(spec, build_dir)
            result["seconds"] = time.monotonic() - t
        except Exception as e:  # noqa: BLE001 - asserted by the test
            result["error"] = e

    thread = threading.Thread(target=compile_hostile)
    thread.start()
    yield thread, result
    thread.join()


@pytest.fixture(scope="session")
def coin(hostile, coin_module):
    """The coin's module; requesting the hostile compile first makes both compile at once."""
    return coin_module


@pytest.fixture(scope="module")
def cli_cache(tmp_path_factory):
    return str(tmp_path_factory.mktemp("cli-cache"))


def expected_columns(coin):
    return {"t": (), "q": (coin.n,), "dq": (coin.n,), "v": (coin.nv,), "nu_s": (coin.nu,),
            "phi_s": (), "kappa_s": (), "V_s": (), "sigma": (), "us": (coin.nu,), "ur": (coin.nr,),
            "tau": (coin.n,), "u": (coin.ni,), "u_cmd": (coin.ni,), "omega": (coin.ni,),
            "sliding": (), "theta_hat": (len(coin.uncertain_parameter_names),)}


def cli_simulate(binary, source, spec, out, cache, controller, t_final, rate, options):
    """`pcdgen simulate` with the same settings: its CSV as columns by name, and its summary."""
    env = dict(os.environ, PCDGEN_CACHE_DIR=cache)
    if os.environ.get("PCDGEN_TEST_PREBUILT"):
        env["CXX"] = os.path.join(source, "tests", "cli", "copying_cxx.sh")
    argv = [binary, "simulate", spec, "--controller", controller, "--t-final", repr(t_final), "--rate", repr(rate),
            "--no-plot", "-q", "--out", out]
    for key, value in options.items():
        argv += ["--" + key.replace("_", "-")] if value is True else ["--" + key.replace("_", "-"), repr(value)]
    subprocess.run(argv, check=True, env=env, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "vertical_coin-%s.csv" % controller), newline="") as f:
        rows = list(csv.reader(f))
    columns = {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}
    with open(os.path.join(out, "vertical_coin-%s.json" % controller)) as f:
        return columns, json.load(f)


# --- compile, and the cache ------------------------------------------------------------------------


def test_compile_is_cached(coin, coin_spec, build_dir):
    """A second compile in the process returns the loaded module; a second process finds the entry
    and only imports it."""
    assert pcdgen.compile(coin_spec, build_dir) is coin, "a second compile in the process returns the loaded module"
    mtime = os.stat(coin.__file__).st_mtime_ns
    t = time.monotonic()
    subprocess.run([sys.executable, "-c", "import pcdgen, sys; m = pcdgen.compile(sys.argv[1], sys.argv[2]); "
                    "assert m.name == 'vertical_coin'", coin_spec, build_dir], check=True)
    warm = time.monotonic() - t
    assert os.stat(coin.__file__).st_mtime_ns == mtime, "the second compile rebuilt the extension"
    assert warm < 10, "the second compile (another process) took %.1f s" % warm
    print("compile: cached (new process) %.1f s" % warm)


def test_names_and_defaults_are_the_reports(coin, coin_spec):
    """Against the analysis report (computed by the CLI, not the generated Model)."""
    report = pcdgen.analyse(coin_spec, design=False)
    assert report["system"] == coin.name == "vertical_coin", "system name"
    assert coin.coordinate_names == report["coordinates"]["s"] + report["coordinates"]["r"], "coordinate names"
    assert coin.input_names == report["actuation"]["inputs"], "input names"
    assert dict(zip(coin.parameter_names, coin.default_parameters)) == report["parameters"], "parameters and defaults"
    assert coin.n == report["dimensions"]["n"] and coin.nu == report["dimensions"]["nu_s"], "dimensions"


def test_generate_writes_the_committed_header(coin_spec, source_dir, tmp_path):
    files = pcdgen.generate(coin_spec, str(tmp_path / "-gen"))
    assert files == [str(tmp_path / "-gen" / "vertical_coin" / "vertical_coin.hpp")], "generate's files: %r" % files
    with open(files[0]) as a, open(os.path.join(source_dir, "generated", "vertical_coin", "vertical_coin.hpp")) as b:
        assert a.read() == b.read(), "the generated header differs from generated/vertical_coin"


# --- simulate against the command line -------------------------------------------------------------


def test_uncertain_parameters(coin):
    assert coin.uncertain_parameter_names == ["m", "J", "Ih"], "uncertain: %s" % coin.uncertain_parameter_names
    assert coin.uncertainty_available, "the coin's Sec. IV-D structure: %s" % coin.uncertainty_note


# The fourth run has the Sec. V-D effects: options passed through by keyword, as the CLI's.
@pytest.mark.parametrize("label, controller, t_final, options", [
    ("pbvc", "pbvc", 8.0, {}), ("pbsc", "pbsc", 30.0, {}), ("cancellation", "cancellation", 10.0, {}),
    ("pbvc with realism", "pbvc", 12.0, REALISM)], ids=["pbvc", "pbsc", "cancellation", "pbvc-realism"])
def test_simulate_is_the_command_lines(coin, pcdgen_binary, source_dir, coin_spec, cli_cache, tmp_path, label,
                                       controller, t_final, options):
    """Shapes, the CLI's CSV and summary, the constraint along q."""
    t = time.monotonic()
    run = coin.simulate(controller=controller, t_final=t_final, dt=1e-3, control_period=1 / RATE, **options)
    seconds = time.monotonic() - t
    samples = math.floor(t_final * RATE) + 1
    summary = run["summary"]
    columns = expected_columns(coin)
    assert set(run) == set(columns) | {"summary"}, "%s: keys %s" % (label, sorted(run))
    for key, shape in columns.items():
        assert run[key].shape == (samples,) + shape, "%s: %s has shape %s" % (label, key, run[key].shape)
    csv_columns, cli = cli_simulate(pcdgen_binary, source_dir, coin_spec, str(tmp_path / "cli"), cli_cache,
                                    controller, t_final, RATE, options)
    assert len(csv_columns["t"]) == samples, "%s: the CLI's CSV has %d rows" % (label, len(csv_columns["t"]))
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
    assert (run["sliding"] == 0).all(), "%s: a sliding term without the robust PBSC" % label
    assert np.allclose(run["theta_hat"], coin.default_parameters[:3], rtol=0, atol=0), "%s: theta_hat moved" % label
    assert len(pairs) == len(csv_columns), "%s: %d CSV columns, %d compared" % (label, len(csv_columns), len(pairs))
    for name, ours in pairs:
        theirs = csv_columns[name]
        # The CSV's numbers are shortest round-trip decimals: equal bit for bit, not only close.
        assert np.array_equal(ours, theirs), "%s: column %s differs from the CLI's CSV (max %g)" % (
            label, name, np.max(np.abs(ours - theirs)))
    for key in ["converged", "t_stop", "samples", "status"]:
        assert summary[key] == cli[key], "%s: summary %s = %r, the CLI's %r" % (label, key, summary[key], cli[key])
    print("%s: %d samples in %.3f s, t_stop = %s, equal to the CLI's CSV" % (label, samples, seconds,
                                                                            summary["t_stop"]))
    assert summary["max_constraint_residual"] < 1e-9, "%s: max_constraint_residual" % label
    if options:  # the plant's parameters are drawn: the constraint below is the nominal coin's
        return
    assert summary["converged"], "%s: the coin converges in %g s" % (label, t_final)
    # The spec's constraints ẋ = ρ cos θ φ̇, ẏ = ρ sin θ φ̇, along q itself (finite differences,
    # not the recorded q̇).
    rho = coin.default_parameters[coin.parameter_names.index("rho")]
    x, y, phi, theta = run["q"].T
    dx, dy, dphi = (np.gradient(c, run["t"]) for c in (x, y, phi))
    residual = np.hypot(dx - rho * np.cos(theta) * dphi, dy - rho * np.sin(theta) * dphi)
    scale = 1 + np.max(np.abs(run["dq"]))
    assert np.max(residual[1:-1]) < 2e-2 * scale, "%s: q violates the constraint (%g)" % (label, np.max(residual))
    assert np.allclose(np.gradient(phi, run["t"])[1:-1], run["dq"][1:-1, 2], atol=2e-2 * scale), \
        "%s: dq is not the derivative of q" % label


def test_a_fault_ends_the_arrays(coin):
    """A run stopped by a fault: the arrays end at the fault's sample, the summary says what happened.
    (The coin starts at max |q_i| = 1 and speeds up past 1.2 within a second.)"""
    run = coin.simulate(t_final=10.0, control_period=0.01, divergence_bound=1.2)
    fault = run["summary"]["fault"]
    assert fault is not None and fault["kind"] == "divergence" and fault["limit"] == 1.2, "fault: %r" % fault
    rows = run["summary"]["samples"]
    assert 0 < rows < 1001 and all(run[k].shape[0] == rows for k in expected_columns(coin)), "fault: %d rows" % rows
    assert run["t"][-1] == fault["t"] and np.array_equal(run["q"][-1], fault["q"]), \
        "fault: the last row is the fault's sample"


def test_run_plot(coin):
    """run.plot(): a matplotlib Figure of ϕs and κs, q by coordinate name, the applied and commanded
    inputs; without matplotlib, an ImportError that names it."""
    run = coin.simulate(controller="pbsc", t_final=3.0, control_period=0.01)
    assert isinstance(run, dict) and type(run).__name__ == "Run", "simulate() returns %s, not a Run (a dict)" % type(run)
    assert type(coin.System().simulate(t_final=0.1)).__name__ == "Run", "System().simulate() returns no Run"
    try:
        import matplotlib.figure
    except ImportError:
        with raises(ImportError, "python3-matplotlib"):
            run.plot()
        return
    figure = run.plot()
    assert isinstance(figure, matplotlib.figure.Figure) and len(figure.axes) == 3, "plot(): %r" % figure
    energy, configuration, inputs = figure.axes
    assert [line.get_label() for line in configuration.lines] == coin.coordinate_names, \
        "plot(): the q lines are %r" % [line.get_label() for line in configuration.lines]
    assert all(np.array_equal(line.get_ydata(), run["q"][:, i]) for i, line in enumerate(configuration.lines)), \
        "plot(): the q lines are not run['q']"
    assert np.array_equal(energy.lines[0].get_ydata(), run["phi_s"]) and energy.get_yscale() == "log", \
        "plot(): phi_s on a log scale"
    assert len(inputs.lines) == 2 * len(coin.input_names) \
        and np.array_equal(inputs.lines[1].get_ydata(), run["u_cmd"][:, 0]), "plot(): u and u_cmd"
    png = io.BytesIO()
    figure.savefig(png, format="png")
    assert png.getvalue().startswith(b"\x89PNG") and len(png.getvalue()) > 10000, "plot(): no PNG"


def test_inertia_error_and_the_adaptive_pbvc(coin):
    """Sec. IV-D from Python: the plant's uncertain parameters off by 30 %; the coin's Qsr is zero, so
    the adaptive PBVC is PBVC run for run (θ̂ stays nominal) and both differ from the exact plant's."""
    adaptive = coin.simulate(controller="adaptive-pbvc", inertia_error=0.3, seed=2, t_final=8.0)
    plain = coin.simulate(controller="pbvc", inertia_error=0.3, seed=2, t_final=8.0)
    assert np.array_equal(adaptive["q"], plain["q"]), "the coin's adaptive PBVC is its PBVC"
    assert adaptive["summary"]["inertia_error"] == 0.3 \
        and set(adaptive["summary"]["theta_hat_final"]) == {"m", "J", "Ih"}, \
        "the summary's Sec. IV-D keys: %r" % adaptive["summary"]["theta_hat_final"]
    assert not np.array_equal(plain["q"], coin.simulate(controller="pbvc", seed=2, t_final=8.0)["q"]), \
        "the inertia error changes the plant"


# --- overrides and bad input -----------------------------------------------------------------------


def test_overrides_and_reset(coin):
    """Parameters and initial state on a System, per call, and reset."""
    s = coin.System()
    base = s.simulate(t_final=1.0)
    s.parameters = {"m": 3.0}
    assert s.parameters[0] == 3.0 and np.array_equal(s.parameters[1:], coin.default_parameters[1:]), \
        "a parameter by name"
    heavier = s.simulate(t_final=1.0)
    assert not np.array_equal(heavier["q"], base["q"]), "a heavier coin moves the same"
    assert np.array_equal(coin.simulate(t_final=1.0, parameters=s.parameters)["q"], heavier["q"]), \
        "per-call parameters"
    s.reset()
    assert np.array_equal(s.simulate(t_final=1.0)["q"], base["q"]), "reset() restores the spec's parameters"
    s.q0 = [0.5, 0.25, 0.0, 0.1]
    assert np.array_equal(s.simulate(t_final=0.1)["q"][0], [0.5, 0.25, 0.0, 0.1]), "q0 override is the first sample"
    assert np.array_equal(s.q0, [0.5, 0.25, 0.0, 0.1]) and np.array_equal(coin.default_q0, base["q"][0]), \
        "q0 property"


@pytest.mark.parametrize("needle, action", [
    ("must have 4 entries, got 2", lambda coin: setattr(coin.System(), "parameters", [1.0, 2.0])),
    ("must have 4 entries, got 5", lambda coin: coin.simulate(parameters=[1] * 5)),
    ("unknown parameter 'mass'", lambda coin: setattr(coin.System(), "parameters", {"mass": 1})),
    ("q0 must have 4 entries", lambda coin: setattr(coin.System(), "q0", [0, 0])),
    ("controller is pbvc, pbsc, cancellation, adaptive-pbvc or robust-pbsc, not 'lqr'",
     lambda coin: coin.simulate(controller="lqr")),
    ("unknown keyword argument 'bogus'", lambda coin: coin.simulate(bogus=1)),
    ("simulate() does not take 'csv'", lambda coin: coin.simulate(csv="x.csv")),
    ("'realism' takes True or False", lambda coin: coin.simulate(realism=1)),
    ("gain: 'nope' is not a gain of vertical_coin", lambda coin: coin.simulate(gain={"nope": 1})),
    ("gain kp.9: kp has entries 0 to 0", lambda coin: coin.simulate(gain={"kp.9": 1})),
    ("'gain' takes a dict", lambda coin: coin.simulate(gain=5)),
    ("t_final needs a finite number > 0, got '-1'", lambda coin: coin.simulate(t_final=-1)),
    ("inertia_error needs a finite number ≥ 0 and < 1", lambda coin: coin.simulate(inertia_error=1)),
    ("samples, more than the limit of 1e+09", lambda coin: coin.simulate(t_final=1e300)),
    ("samples, more than the limit of 1e+09", lambda coin: coin.simulate(rate=1e300)),
    ("not in D(q0)", lambda coin: coin.simulate(dq0=[1, 0, 0, 0])),
], ids=["short-parameters", "long-parameters", "unknown-parameter", "short-q0", "controller", "unknown-keyword",
        "csv-keyword", "realism-1", "unknown-gain", "gain-entry", "gain-5", "negative-t_final", "inertia_error-1",
        "t_final-1e300", "rate-1e300", "inadmissible-dq0"])
def test_bad_input_is_a_value_error(coin, needle, action):
    with raises(ValueError, needle):
        action(coin)


# Every number keyword by the command line's rule (runtime/pcdgen/settings.hpp): NaN and ±inf are
# refused where a finite number is meant, and where the option takes no negative value, negative
# ones; NaN delta_m used to switch switching off without a word.
NUMBER_KEYWORDS = ("t_final", "dt", "rate", "delta_m", "eps_v", "eps_r", "eps_dr", "separation", "noise_s", "noise_r",
                   "param_spread", "velocity_filter", "coulomb", "inertia_error", "adaptation_gain", "sliding_gain",
                   "sliding_layer")


@pytest.mark.parametrize("keyword, bad", [
    (keyword, bad) for keyword in NUMBER_KEYWORDS
    for bad in (float("nan"), float("inf"), -float("inf")) + ((-1.0,) if keyword != "sliding_gain" else ())])
def test_bad_number_refused(coin, keyword, bad):
    with raises(ValueError, "%s needs a" % keyword):
        coin.simulate(**{keyword: bad})


def test_gain_is_the_command_lines_gain(coin, coin_spec):
    """gain= is the command line's --gain (the same table): the PBVC's own values, read from the spec
    here, reproduce the run bit for bit, another ks changes it."""
    yaml = pytest.importorskip("yaml", reason="python3-yaml, installed by scripts/install-deps.sh")
    with open(coin_spec) as f:
        control = yaml.safe_load(f)["control"]
    own = control.get("pbvc", {}).get("gains", {})
    pbvc_ks = own.get("ks", control["gains"]["ks"])
    pbvc_kd = own.get("kd", control["gains"]["kd"])  # a per-coordinate list or one value
    spec_gains = {"ks": float(pbvc_ks), "kd": float(pbvc_kd[0] if isinstance(pbvc_kd, list) else pbvc_kd)}
    base = coin.System().simulate(t_final=1.0)
    assert np.array_equal(coin.simulate(t_final=1.0, gain=spec_gains)["q"], base["q"]), "gain= at the spec's values"
    assert not np.array_equal(coin.simulate(t_final=1.0, gain={"ks": 2 * spec_gains["ks"]})["q"], base["q"]), \
        "gain= with twice the spec's ks changes the run"


def test_memory_bound_refused_before_allocating(coin):
    """A run within the sample bound whose arrays would not fit the memory bound is refused before any
    array is allocated: 1e8 samples of the coin's rows are 23 GiB."""
    row_bytes = 8 * (1 + 2 * coin.n + coin.nv + 2 * coin.nu + 3 + coin.nr + coin.n + 3 * coin.ni + 1
                     + len(coin.uncertain_parameter_names)) + 4
    with raises(ValueError, "GiB of arrays, more than the limit of 4 GiB") as e:
        coin.simulate(t_final=1e5, dt=1e-3)
    assert ("samples of %d bytes" % row_bytes) in str(e.value), "the recording's row size: %s" % e.value


@pytest.mark.parametrize("what", ["compile", "analyse"])
def test_spec_error_is_located(coin, coin_spec, build_dir, tmp_path, what):
    """CliError with the spec's file, line and message."""
    with open(coin_spec) as f:
        text = f.read()
    bad_spec = str(tmp_path / "bad coin.yaml")
    lines = text.replace("phi: u_roll", "psi: u_roll").splitlines()
    assert lines != text.splitlines(), "the bad spec differs from the coin's"
    with open(bad_spec, "w") as f:
        f.write("\n".join(lines) + "\n")
    line = next(i + 1 for i, l in enumerate(lines) if "psi: u_roll" in l)
    action = {"compile": lambda: pcdgen.compile(bad_spec, build_dir), "analyse": lambda: pcdgen.analyse(bad_spec)}
    with raises(pcdgen.CliError, "'psi' is not a coordinate") as e:
        action[what]()
    d = e.value.diagnostics[0] if e.value.diagnostics else None
    assert e.value.returncode == 1 and d is not None and d.file == bad_spec and d.line == line, \
        "%s: diagnostics %r, exit %s (expected %s line %d)" % (what, e.value.diagnostics, e.value.returncode,
                                                                bad_spec, line)


def test_missing_spec(tmp_path):
    with raises(pcdgen.CliError, "cannot open the spec file"):
        pcdgen.analyse(str(tmp_path / "none.yaml"))


def test_no_binary_is_the_modules_error(coin_spec, tmp_path, monkeypatch):
    """No command line to run (PCDGEN naming nothing): the module's own error, not a bare OSError."""
    monkeypatch.setenv("PCDGEN", str(tmp_path / "no-such-pcdgen"))
    with raises(pcdgen.PcdgenError, "cannot run the pcdgen command line"):
        pcdgen.analyse(coin_spec)


# --- the hostile names, and the build directory's name -----------------------------------------------


def test_hostile_names(coin, hostile, build_dir):
    """System std, parameters Model, Params, ..., inputs stdin, stderr: compiled beside the coin."""
    thread, result = hostile
    thread.join()
    entries = sorted(os.listdir(build_dir))
    assert len(entries) == 2, "two cache entries (coin, std), not %r: a rejected spec left one?" % entries
    assert "error" not in result, "the hostile spec does not compile: %s" % result.get("error")
    m = result["module"]
    assert m.name == "std" and m.coordinate_names == ["P", "G", "M", "sigma"], "hostile names: %r" % m.coordinate_names
    assert m.input_names == ["stdin", "stderr"] and "PCDGEN_RUNTIME_VERSION" in m.parameter_names, "hostile inputs"
    run = m.simulate(controller="pbvc", t_final=0.2)
    # From rest at ϕs(q0) = 11.25 the passive loop can only lower ϕs (as hostile_names_test.sh).
    assert abs(run["phi_s"][0] - 11.25) < 1e-12 and 0 < run["phi_s"][-1] < 11.25, "hostile: phi_s %r" % run["phi_s"][-1]
    assert run["summary"]["max_constraint_residual"] < 1e-6, "hostile: constraint"
    print("hostile spec std.yaml: compiled in %.1f s, imported, simulated" % result["seconds"])


def test_no_command_in_the_build_directorys_name_ran(coin, hostile, build_dir):
    """Last: after every compile into the directory whose name holds shell commands."""
    hostile[0].join()
    top = os.path.dirname(build_dir)
    pwned = [os.path.join(d, f) for d, _, fs in os.walk(top) for f in fs if f == "PWNED"]
    assert not pwned and not os.path.exists("PWNED"), "a command in the build directory's name ran: %r" % pwned
