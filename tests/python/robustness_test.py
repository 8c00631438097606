"""The robustness study (generator/python/pcdgen/robustness.py, docs/robustness.md) end to end.

A tiny study (the vertical coin, PBVC and PBSC, two error levels, three runs each, 12 s): run on
one local worker by `pcdgen robustness`, and from Python on a cluster this test starts (a
scheduler and two worker processes, reached by its address), the two runs.csv are byte-identical;
every aggregate of cells.csv and summary.json is recomputed here from runs.csv; each run's seed
and initial state follow from its key; a hostile output directory name works and runs nothing;
bad options give a clear error and write nothing.

Environment (tests/python/CMakeLists.txt): PYTHONPATH (the package), PCDGEN (build/pcdgen),
PCDGEN_SOURCE_DIR. Skips only when NumPy, pybind11 or Dask is missing.
"""

import csv
import json
import math
import os
import shutil
import subprocess
import time
import types

import pytest

pytest.importorskip("numpy", reason="python3-numpy")
pytest.importorskip("pybind11", reason="python3-pybind11")
distributed = pytest.importorskip("dask.distributed", reason="python3-distributed")

import pcdgen  # noqa: E402
from pcdgen import _study_grid, robustness  # noqa: E402

FILES = ("runs.csv", "cells.csv", "cells.md", "summary.json")


def cli(binary, arguments, cwd):
    return subprocess.run([binary, "robustness"] + arguments, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True,
                          text=True, timeout=600)


def read(path):
    with open(path, "rb") as f:
        return f.read()


@pytest.fixture(scope="module")
def work(private_cache, tmp_path_factory):
    """The test's folder; the private PCDGEN_CACHE_DIR gives a fresh compile, the study's and the CLI's."""
    return str(tmp_path_factory.mktemp("robustness"))


@pytest.fixture(scope="module")
def study(work, coin_spec, pcdgen_binary):
    """The study on one worker through the command line, on two worker processes of a cluster started
    here (by its address), and on the caller's own client (client=), which it must reuse, not close."""
    s = types.SimpleNamespace(work=work)
    start = time.monotonic()
    s.coin = pcdgen.compile(coin_spec)
    print("compile %.1f s" % (time.monotonic() - start))
    # The error the lead's simulator applies to the uncertain inertial parameters, where it has
    # landed; else param_spread (every parameter scaled by 1 + U(−X, X)) stands in.
    try:
        s.coin.simulate(inertia_error=0.1, t_final=0.002)
        s.error_option = "inertia_error"
    except ValueError:
        s.error_option = "param_spread"
    arguments = ["--controllers", "pbvc,pbsc", "--errors", "0,0.3", "--error-option",
                 s.error_option.replace("_", "-"), "--runs", "3", "--batch-size", "2", "--t-final", "12", "--seed", "7",
                 "-q"]
    s.one = os.path.join(work, "one")
    s.one_run = cli(pcdgen_binary, [coin_spec] + arguments + ["--workers", "1", "--out", s.one], cwd=work)
    print("one worker: %.1f s" % (time.monotonic() - start))
    s.two = os.path.join(work, "two")
    s.mine = os.path.join(work, "client")
    s.bad_clients = []
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  local_directory=os.path.join(work, "dask")) as cluster:
        s.result = robustness.run_study([coin_spec], controllers=["pbvc", "pbsc"], errors=[0.3, 0.0], runs=3,
                                        batch_size=1, t_final=12, seed=7, error_option=s.error_option,
                                        scheduler=cluster.scheduler_address, out=s.two, quiet=True)
        with distributed.Client(cluster) as client:
            s.workers_used = len(client.scheduler_info()["workers"])
            s.reused = robustness.run_study([coin_spec], controllers=["pbvc", "pbsc"], errors=[0.3, 0.0], runs=3,
                                            batch_size=3, t_final=12, seed=7, error_option=s.error_option,
                                            client=client, out=s.mine, quiet=True, plot=False)
            s.client_status = client.status
            for bad, why in ((dict(client="tcp://127.0.0.1:1"), "not a dask.distributed.Client"),
                             (dict(client=client, workers=1), "not both")):
                try:
                    robustness.run_study([coin_spec], controllers=["pbvc"], errors=[0.0], runs=1, quiet=True, **bad)
                    s.bad_clients.append((bad, why, None))
                except robustness.StudyError as e:
                    s.bad_clients.append((bad, why, e))
    print("two workers: %.1f s" % (time.monotonic() - start))
    return s


@pytest.fixture(scope="module")
def runs(study):
    with open(os.path.join(study.one, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


# --- the study on one worker, two, and the caller's client ------------------------------------------


def test_one_worker_through_the_command_line(study):
    r = study.one_run
    assert r.returncode == 0, "one worker: exit %d\n%s" % (r.returncode, r.stderr)


def test_the_cluster_had_two_workers(study):
    assert study.workers_used == 2, "the cluster had %d workers, not 2" % study.workers_used


def test_the_callers_client_is_reused_not_closed(study):
    assert study.client_status == "running", "run_study closed the caller's client (%s)" % study.client_status
    assert study.reused["files"] == [os.path.join(study.mine, n) for n in FILES], \
        "files written on the caller's client: %r" % study.reused["files"]


def test_bad_clients_refused(study):
    assert len(study.bad_clients) == 2
    for bad, why, error in study.bad_clients:
        assert error is not None, "client=%r accepted" % (bad,)
        assert why in str(error), "client=%r: %s" % (bad, error)


@pytest.mark.parametrize("name", FILES)
def test_one_worker_and_two_give_the_same_files(study, name):
    assert read(os.path.join(study.one, name)) == read(os.path.join(study.two, name)), \
        "%s differs between one worker and two (batch sizes 2 and 1, errors given in another order)" % name


@pytest.mark.parametrize("name", FILES[:3])
def test_the_callers_client_gives_the_same_files(study, name):
    assert read(os.path.join(study.one, name)) == read(os.path.join(study.mine, name)), \
        "%s differs between one worker and the caller's client" % name


def test_study_plot(study):
    """Study.plot(): one panel for the coin, one line per controller, each at the cells' success rates."""
    figure_module = pytest.importorskip("matplotlib.figure", reason="python3-matplotlib")
    figure = study.result.plot()
    assert isinstance(figure, figure_module.Figure), "Study.plot() did not return a matplotlib Figure"
    lines = {line.get_label(): line for line in figure.axes[0].get_lines()}
    assert sorted(lines) == ["pbsc", "pbvc"], "Study.plot() lines: %r" % sorted(lines)
    for c in study.result["summary"]["cells"]:
        points = dict(zip(lines[c["controller"]].get_xdata(), lines[c["controller"]].get_ydata()))
        assert points.get(c["inertia_error"]) == c["statistics"]["success_rate"], \
            "Study.plot(): %s at %s is %r, the cell says %r" % (c["controller"], c["inertia_error"],
                                                               points.get(c["inertia_error"]),
                                                               c["statistics"]["success_rate"])


def test_the_output_files(study):
    assert os.path.isfile(os.path.join(study.one, "success.png")) or not shutil.which("gnuplot"), "no success.png"
    assert sorted(os.listdir(study.one)) == sorted(robustness.FILES if shutil.which("gnuplot") else
                                                   [f for f in robustness.FILES if f != "success.png"]), \
        "unexpected files in the output: %r" % os.listdir(study.one)


# --- runs.csv: every run of the grid once, each seed and initial state from its key ------------------


def test_runs_in_key_order_and_paired(runs):
    assert len(runs) == 12, "runs.csv has %d rows, not 12" % len(runs)
    keys = [(r["controller"], float(r["inertia_error"]), int(r["run"])) for r in runs]
    assert keys == [(c, e, i) for c in ("pbvc", "pbsc") for e in (0.0, 0.3) for i in range(3)], \
        "runs.csv is not in key order: %r" % keys
    # Paired runs: run k at one error has the same seed (state, noise, plant) for both controllers.
    assert len({r["seed"] for r in runs}) == 6, "not 6 seeds for 2 errors x 3 runs: %r" % [r["seed"] for r in runs]
    for r in runs:
        twin = [t for t in runs if t["inertia_error"] == r["inertia_error"] and t["run"] == r["run"]]
        assert len({(t["seed"], t["q0"]) for t in twin}) == 1, "run %s: controllers not paired" % r["run"]


def test_seeds_and_initial_states_from_the_key(study, runs):
    q0 = list(study.coin.default_q0)
    for r in runs:
        key = (r["controller"], float(r["inertia_error"]), int(r["run"]))
        seed = _study_grid.run_seed(7, "vertical_coin", *key)
        assert int(r["seed"]) == seed, "run %r: seed %s, not %d" % (key, r["seed"], seed)
        assert seed != _study_grid.run_seed(7, "vertical_coin", *key, paired=False), "paired and unpaired seeds agree"
        drawn = [float(x) for x in r["q0"].split()]
        assert drawn == _study_grid.initial_configuration(q0, study.coin.ns, 0.1, 0.2, seed), \
            "run %s: q0 not its draw" % r["seed"]
        assert all(abs(d - q) <= (0.1 if i < study.coin.ns else 0.2) for i, (d, q) in enumerate(zip(drawn, q0))), \
            "run %s: q0 outside the box" % r["seed"]
        assert r["stop_phi"] != "", "run %s: no stop_phi" % r["seed"]


def test_the_success_rule(runs):
    """Independently: converged, status ok, no fault, ϕs ≤ stop_phi, shape ≤ 5°; and the first
    condition failed."""
    for r in runs:
        if r["fault"] != "" or r["status"] != "ok":
            reason = "fault"
        elif r["converged"] != "1":
            reason = "not stopped"
        elif r["phi_s_final"] == "" or not float(r["phi_s_final"]) <= float(r["stop_phi"]):
            reason = "phi_s above stop_phi"
        elif r["error_r_max"] == "" or not float(r["error_r_max"]) <= 0.0873:
            reason = "shape error"
        else:
            reason = ""
        assert r["failure"] == reason and (r["success"] == "1") == (reason == ""), \
            "run %s: success %s, failure %r against the rule (%r)" % (r["seed"], r["success"], r["failure"], reason)
        if r["success"] == "1":
            assert r["t_stop"] != "", "run %s succeeded without a t_stop" % r["seed"]
    assert any(r["success"] == "1" for r in runs), "no run succeeded: the study checks nothing"


@pytest.mark.parametrize("controller", ["pbvc", "adaptive-pbvc"])
def test_a_run_recomputed_here_is_the_same(study, runs, coin_spec, controller):
    """A run recomputed in this process gives the same row (no worker state); on the coin, where
    Qsr ≡ 0, the adaptive PBVC of the same paired run is the PBVC run for run (docs/design.md)."""
    settings = robustness._settings([coin_spec], robustness._study_settings.from_keywords(dict(
        controllers=["pbvc"], errors=[0.3], runs=3, seed=7, error_option=study.error_option, t_final=12,
        batch_size=1)))
    last = [r for r in runs if r["controller"] == "pbvc" and r["inertia_error"] == "0.3" and r["run"] == "2"][0]
    task = robustness._task(settings, coin_spec, b"", "vertical_coin", controller, 0.3, [2], None, 0.1)
    again = robustness._study_runs.run_one(study.coin, task, 2)
    assert repr(again["phi_s_final"]) == last["phi_s_final"] and str(again["seed"]) == last["seed"] \
        and repr(again["t_stop"]) == last["t_stop"], \
        "%s: the paired run repeated here differs: %r vs %r" % (controller, again["phi_s_final"], last["phi_s_final"])


# --- the aggregates, recomputed from runs.csv ----------------------------------------------------------


def number(text):
    return None if text == "" else float(text)


def percentile(values, q):
    v = sorted(values)
    return v[math.ceil(q * len(v)) - 1] if v else None


def median(values):
    v = sorted(values)
    n = len(v)
    return None if n == 0 else (v[n // 2] if n % 2 else (v[n // 2 - 1] + v[n // 2]) / 2)


def close(a, b):
    return (a is None and b is None) or (a is not None and b is not None and math.isclose(a, b, rel_tol=1e-12))


@pytest.fixture(scope="module")
def aggregates(study):
    with open(os.path.join(study.one, "cells.csv"), newline="") as f:
        cells = list(csv.DictReader(f))
    with open(os.path.join(study.one, "summary.json")) as f:
        summary = json.load(f)
    return cells, summary


def test_the_aggregates(study, runs, aggregates):
    cells, summary = aggregates
    assert len(cells) == 4 and len(summary["cells"]) == 4, "not 4 cells"
    for cell, js in zip(cells, summary["cells"]):
        mine = [r for r in runs if r["controller"] == cell["controller"] and r["inertia_error"] == cell["inertia_error"]]
        ok = [r for r in mine if r["success"] == "1"]
        label = "%s %s" % (cell["controller"], cell["inertia_error"])
        st = js["statistics"]
        assert js["controller"] == cell["controller"] and js["inertia_error"] == float(cell["inertia_error"]), \
            "%s: summary.json's cell is another" % label
        assert int(cell["runs"]) == len(mine) == st["runs"] == 3, "%s: runs" % label
        assert int(cell["successes"]) == len(ok) == st["successes"], "%s: successes" % label
        assert close(float(cell["success_rate"]), len(ok) / len(mine)), "%s: success rate" % label
        assert int(cell["converged"]) == sum(r["converged"] == "1" for r in mine), "%s: converged" % label
        for column, reason in (("faults", "fault"), ("not_stopped", "not stopped"),
                               ("phi_s_above_stop_phi", "phi_s above stop_phi"), ("shape_error", "shape error")):
            count = sum(r["failure"] == reason for r in mine)
            assert int(cell[column]) == count == st["failures"][reason], "%s: %s" % (label, column)
        assert len(ok) + sum(st["failures"].values()) == len(mine), "%s: successes and failures do not add up" % label
        times = [float(r["t_stop"]) for r in ok]
        assert close(number(cell["t_stop_median"]), median(times)) and close(st["t_stop"]["median"], median(times)), \
            "%s: t_stop median" % label
        assert close(number(cell["t_stop_p90"]), percentile(times, 0.9)), "%s: t_stop p90" % label
        for key in ("error_s_final", "error_r_max"):
            values = [float(r[key]) for r in mine if r[key] != ""]
            assert close(number(cell[key + "_median"]), median(values)), "%s: %s median" % (label, key)
            assert close(number(cell[key + "_p90"]), percentile(values, 0.9)), "%s: %s p90" % (label, key)
            assert close(st[key]["p90"], percentile(values, 0.9)), "%s: summary %s p90" % (label, key)
        peaks = [[float(x) for x in r["peak_u"].split()] for r in mine]
        assert cell["inputs"].split() == list(study.coin.input_names), "%s: inputs" % label
        for i, name in enumerate(study.coin.input_names):
            column = [p[i] for p in peaks]
            assert close(float(cell["peak_u_median"].split()[i]), median(column)), "%s: peak %s median" % (label, name)
            assert close(float(cell["peak_u_max"].split()[i]), max(column)), "%s: peak %s max" % (label, name)
            assert close(st["peak_u"][name]["max"], max(column)), "%s: summary peak %s max" % (label, name)
            assert max(column) <= 20 + 1e-9, "%s: %s beyond its 20 N m limit" % (label, name)
        # The coin's traction block: the cell's figures recomputed from the runs' own.
        ratios = [float(r["traction_peak_ratio"]) for r in mine if r["traction_peak_ratio"] != ""]
        fractions = [float(r["traction_exceeded_fraction"]) for r in mine]
        assert len(ratios) == len(mine) and all(x > 0 for x in ratios), "%s: traction peaks %r" % (label, ratios)
        assert all(0 <= f <= 1 for f in fractions), "%s: traction fractions %r" % (label, fractions)
        assert close(number(cell["traction_peak_ratio_max"]), max(ratios)) \
            and close(number(cell["traction_peak_ratio_median"]), median(ratios)) \
            and close(st["traction_peak_ratio"]["max"], max(ratios)), "%s: traction peak ratio" % label
        assert close(number(cell["traction_exceeded_fraction_max"]), max(fractions)), "%s: traction fraction" % label


def test_the_summarys_settings(study, aggregates):
    settings = aggregates[1]["settings"]
    assert settings["error_option"] == study.error_option and settings["runs"] == 3 and settings["seed"] == 7 \
        and "pcdgen robustness" in settings["command"], "summary.json's settings: %r" % settings


# --- a hostile output directory name: an ordinary name, nothing run -----------------------------------


def test_hostile_out_is_a_name(work, coin_spec, pcdgen_binary, source_dir):
    hostile = "o'brien\n$(touch PWNED) `touch PWNED2`;\"x"
    r = cli(pcdgen_binary, [coin_spec, "--controllers", "pbvc", "--errors", "0", "--runs", "1", "--t-final", "2",
                            "--workers", "1", "-q", "--out", hostile], cwd=work)
    assert r.returncode == 0, "hostile --out: exit %d\n%s" % (r.returncode, r.stderr)
    assert os.path.isfile(os.path.join(work, hostile, "runs.csv")), "hostile --out: no runs.csv there"
    assert not any(os.path.exists(os.path.join(d, p)) for d in (work, source_dir, os.getcwd())
                   for p in ("PWNED", "PWNED2")), "hostile --out: a command ran"
    assert not [n for n in os.listdir(os.path.join(work, hostile)) if n.startswith(".pcdgen")], \
        "a temporary left behind"


# --- bad options: a clear message, no output ---------------------------------------------------------


BAD_OPTIONS = [
    (["--runs", "0"], 1, "runs must be a whole number from 1"),
    (["--controllers", "lqr"], 1, "lqr"),
    (["--controllers", "pbvc,pbvc"], 1, "named twice"),
    (["--errors", "0,1.5"], 1, "below 1"),
    (["--errors", "0,x"], 2, "--errors: expected a number, got 'x'"),
    (["--workers", "0"], 1, "workers must be"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], 1, "not both"),
    (["--noise-s", "-1"], 1, "noise_s must be at least 0"),
    (["--t-final", "0"], 1, "t_final must be positive"),
    (["--bogus"], 2, "unrecognized arguments: --bogus"),
    (["--out", ""], 2, "must not be empty"),
]


@pytest.mark.parametrize("extra, code, message", BAD_OPTIONS, ids=[" ".join(e) for e, _, _ in BAD_OPTIONS])
def test_bad_option_refused_with_no_output(work, coin_spec, pcdgen_binary, tmp_path, extra, code, message):
    out = str(tmp_path / "out")
    r = cli(pcdgen_binary, [coin_spec, "--runs", "1", "--t-final", "1", "-q", "--out", out] + extra, cwd=work)
    assert r.returncode == code and message in r.stderr, \
        "%r: exit %d (not %d), stderr %r (wanted %r)" % (extra, r.returncode, code, r.stderr, message)
    assert not os.path.exists(out), "%r: %s was made" % (extra, out)


def test_out_a_file_refused(work, coin_spec, pcdgen_binary):
    not_a_dir = os.path.join(work, "file")
    with open(not_a_dir, "w") as f:
        f.write("x")
    r = cli(pcdgen_binary, [coin_spec, "--runs", "1", "--out", not_a_dir, "-q"], cwd=work)
    assert r.returncode == 1 and "exists and is not a directory" in r.stderr, "--out a file: %r" % r.stderr


def test_bad_spec_refused(work, coin_spec, pcdgen_binary):
    bad_spec = os.path.join(work, "bad.yaml")
    with open(coin_spec) as f:
        text = f.read()
    with open(bad_spec, "w") as f:
        f.write(text.replace("tau: {phi: u_roll, theta: u_steer}", "tau: {psi: u_roll, theta: u_steer}"))
    r = cli(pcdgen_binary, [bad_spec, "--runs", "1", "--out", os.path.join(work, "badspec"), "-q"], cwd=work)
    assert r.returncode == 1 and "'psi' is not a coordinate" in r.stderr \
        and not os.path.exists(os.path.join(work, "badspec")), "a bad spec: exit %d, %r" % (r.returncode, r.stderr)


def test_missing_spec_refused(work, pcdgen_binary):
    r = cli(pcdgen_binary, [os.path.join(work, "missing.yaml"), "--runs", "1", "--out", os.path.join(work, "missing"),
                            "-q"], cwd=work)
    assert r.returncode == 1 and "missing.yaml" in r.stderr, "a missing spec: exit %d, %r" % (r.returncode, r.stderr)


def test_no_python_with_dask(work, coin_spec, pcdgen_binary):
    """No interpreter with Dask: pcdgen says so (exit 3) and runs nothing."""
    r = subprocess.run([pcdgen_binary, "robustness", coin_spec, "--out", os.path.join(work, "nopython")], cwd=work,
                       env=dict(os.environ, PCDGEN_PYTHON=os.path.join(work, "no-such-python")),
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    assert r.returncode == 3 and "no Python with Dask" in r.stderr and "python3-distributed" in r.stderr \
        and not os.path.exists(os.path.join(work, "nopython")), "no python: exit %d, %r" % (r.returncode, r.stderr)


def test_negative_workers_refused(work, coin_spec):
    with pytest.raises(robustness.StudyError) as e:
        robustness.run_study([coin_spec], controllers=["pbvc"], errors=[0.0], runs=1, out=os.path.join(work, "py"),
                             workers=-1)
    assert "workers" in str(e.value) and not os.path.exists(os.path.join(work, "py")), "workers=-1: %s" % e.value


# --- a spec with no parameter marked uncertain ---------------------------------------------------------


@pytest.fixture(scope="module")
def plain_spec(work, coin_spec):
    """The coin with no parameter marked uncertain, and its rolling radius, a measured length, kept
    out of the parameter spread (spread: false)."""
    with open(coin_spec) as f:
        coin_text = f.read()
    plain = coin_text.replace(", uncertain: 0.6}", "}")
    assert coin_text.count(", uncertain: 0.6}") == 3 and ", uncertain:" not in plain, "the coin still marks uncertain"
    rho_line = "description: rolling radius (the paper's r)}"
    assert plain.count(rho_line) == 1, "the coin's rho line changed"
    plain = plain.replace(rho_line, "description: rolling radius, spread: false}")
    path = os.path.join(work, "plain_coin.yaml")
    with open(path, "w") as f:
        f.write(plain.replace("system: vertical_coin", "system: plain_coin"))
    return path


def test_defaults_without_uncertain_parameters(work, plain_spec, pcdgen_binary):
    """Left to their defaults, the error option becomes param-spread and the Sec. IV-D controllers
    (which need uncertain parameters) are left out, each said on stderr."""
    out = os.path.join(work, "plain")
    r = cli(pcdgen_binary, [plain_spec, "--runs", "1", "--errors", "0,0.1", "--t-final", "2", "--workers", "1",
                            "--no-plot", "--out", out], cwd=work)
    assert r.returncode == 0, "defaults on a spec without uncertain parameters: exit %d, %r" % (r.returncode, r.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        settings = json.load(f)["settings"]
    assert settings["error_option"] == "param_spread", "default error option %r" % settings["error_option"]
    assert settings["controllers"] == ["pbvc", "pbsc", "cancellation"], "default controllers %r" % settings["controllers"]
    assert "--error-option param-spread" in r.stderr and "adaptive-pbvc is left out" in r.stderr, \
        "the defaults are not said: %r" % r.stderr
    assert settings["specs"][0]["spread_parameters"] == ["m", "J", "Ih"], \
        "spread parameters %r" % settings["specs"][0]["spread_parameters"]
    assert "--param-spread perturbs m, J, Ih; kept nominal (spread: false): rho" in r.stderr, \
        "the study does not say what the spread perturbs: %r" % r.stderr


def test_explicit_inertia_error_names_the_fix(work, plain_spec, pcdgen_binary):
    r = cli(pcdgen_binary, [plain_spec, "--runs", "1", "--errors", "0,0.1", "--t-final", "2", "--error-option",
                            "inertia-error", "--controllers", "pbvc", "--out", os.path.join(work, "plain2"), "-q"],
            cwd=work)
    assert r.returncode == 1 and "uncertain: FRACTION" in r.stderr and "param-spread" in r.stderr \
        and not os.path.exists(os.path.join(work, "plain2")), "explicit inertia-error: exit %d, %r" % (
            r.returncode, r.stderr)


def test_explicit_adaptive_pbvc_names_the_fix(work, plain_spec, pcdgen_binary):
    r = cli(pcdgen_binary, [plain_spec, "--runs", "1", "--errors", "0", "--t-final", "2", "--controllers",
                            "adaptive-pbvc", "--out", os.path.join(work, "plain3"), "-q"], cwd=work)
    assert r.returncode == 1 and "every system refuses it" in r.stderr and "uncertain" in r.stderr, \
        "explicit adaptive-pbvc: exit %d, %r" % (r.returncode, r.stderr)
