"""The robustness study (generator/python/pcdgen/robustness.py, docs/robustness.md) end to end.

A tiny study (the vertical coin, PBVC and PBSC, two error levels, three runs each, 12 s): run on
one local worker by `pcdgen robustness`, and from Python on a cluster this test starts (a
scheduler and two worker processes, reached by its address), the two runs.csv are byte-identical;
every aggregate of cells.csv and summary.json is recomputed here from runs.csv; each run's seed
and initial state follow from its key; a hostile output directory name works and runs nothing;
bad options give a clear error and write nothing.

Environment (tests/python/CMakeLists.txt): PYTHONPATH (the package), PCDGEN (build/pcdgen),
PCDGEN_SOURCE_DIR. Exit 77 (skip) only when NumPy, pybind11 or Dask is missing.
"""

import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

try:
    import numpy  # noqa: F401
    import pybind11  # noqa: F401
    from dask import distributed
except ImportError as e:
    print("skipped: %s" % e)
    sys.exit(77)

import pcdgen
from pcdgen import _study_grid, robustness

# Dask's worker processes are spawned: they import this file as a module, which must not run the
# test again (the `if __name__ == "__main__"` idiom that any script calling run_study needs).


def main():
    SOURCE = os.environ.get("PCDGEN_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    COIN = os.path.join(SOURCE, "systems", "vertical_coin.yaml")
    PCDGEN = os.environ["PCDGEN"]
    work = tempfile.mkdtemp(prefix="pcdgen-robustness-test-")
    os.environ["PCDGEN_CACHE_DIR"] = os.path.join(work, "cache")  # a fresh compile, the study's and the CLI's
    failures = []


    def check(condition, message):
        if not condition:
            failures.append(message)
            print("FAIL: " + message)


    def cli(arguments, cwd):
        argv = [PCDGEN, "robustness"] + arguments
        r = subprocess.run(argv, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=600)
        return r


    start = time.monotonic()
    coin = pcdgen.compile(COIN)
    print("compile %.1f s" % (time.monotonic() - start))

    # The error the lead's simulator applies to the uncertain inertial parameters, where it has landed;
    # else param_spread (every parameter scaled by 1 + U(−X, X)) stands in.
    try:
        coin.simulate(inertia_error=0.1, t_final=0.002)
        error_option = "inertia_error"
    except ValueError:
        error_option = "param_spread"
    print("error option: %s" % error_option)

    STUDY = ["--controllers", "pbvc,pbsc", "--errors", "0,0.3", "--error-option", error_option.replace("_", "-"),
             "--runs", "3", "--batch-size", "2", "--t-final", "12", "--seed", "7", "-q"]

    # --- one worker, through the command line -----------------------------------------------------
    one = os.path.join(work, "one")
    r = cli([COIN] + STUDY + ["--workers", "1", "--out", one], cwd=work)
    check(r.returncode == 0, "one worker: exit %d\n%s" % (r.returncode, r.stderr))
    print("one worker: %.1f s" % (time.monotonic() - start))

    # --- two worker processes of a cluster started here, by its address -----------------------------
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  local_directory=os.path.join(work, "dask")) as cluster:
        two = os.path.join(work, "two")
        result = robustness.run_study([COIN], controllers=["pbvc", "pbsc"], errors=[0.3, 0.0], runs=3, batch_size=1,
                                      t_final=12, seed=7, error_option=error_option, scheduler=cluster.scheduler_address,
                                      out=two, quiet=True)
        with distributed.Client(cluster) as client:
            workers_used = len(client.scheduler_info()["workers"])
            # The caller's own client (client=), reused, not closed: the same results as above.
            mine = os.path.join(work, "client")
            reused = robustness.run_study([COIN], controllers=["pbvc", "pbsc"], errors=[0.3, 0.0], runs=3,
                                          batch_size=3, t_final=12, seed=7, error_option=error_option,
                                          client=client, out=mine, quiet=True, plot=False)
            check(client.status == "running", "run_study closed the caller's client (%s)" % client.status)
            for bad, why in ((dict(client="tcp://127.0.0.1:1"), "not a dask.distributed.Client"),
                             (dict(client=client, workers=1), "not both")):
                try:
                    robustness.run_study([COIN], controllers=["pbvc"], errors=[0.0], runs=1, quiet=True, **bad)
                    check(False, "client=%r accepted" % (bad,))
                except robustness.StudyError as e:
                    check(why in str(e), "client=%r: %s" % (bad, e))
    check(workers_used == 2, "the cluster had %d workers, not 2" % workers_used)
    check(reused["files"] == [os.path.join(mine, n) for n in ("runs.csv", "cells.csv", "cells.md", "summary.json")],
          "files written on the caller's client: %r" % reused["files"])
    print("two workers: %.1f s" % (time.monotonic() - start))


    def read(path):
        with open(path, "rb") as f:
            return f.read()


    for name in ("runs.csv", "cells.csv", "cells.md", "summary.json"):
        check(read(os.path.join(one, name)) == read(os.path.join(two, name)),
              "%s differs between one worker and two (batch sizes 2 and 1, errors given in another order)" % name)
    for name in ("runs.csv", "cells.csv", "cells.md"):
        check(read(os.path.join(one, name)) == read(os.path.join(mine, name)),
              "%s differs between one worker and the caller's client" % name)

    # Study.plot(): one panel for the coin, one line per controller, each at the cells' success rates.
    try:
        from matplotlib.figure import Figure
    except ImportError:
        Figure = None
    if Figure is not None:
        figure = result.plot()
        check(isinstance(figure, Figure), "Study.plot() did not return a matplotlib Figure")
        ax = figure.axes[0]
        lines = {line.get_label(): line for line in ax.get_lines()}
        check(sorted(lines) == ["pbsc", "pbvc"], "Study.plot() lines: %r" % sorted(lines))
        for c in result["summary"]["cells"]:
            line = lines.get(c["controller"])
            if line is None:
                continue
            points = dict(zip(line.get_xdata(), line.get_ydata()))
            check(points.get(c["inertia_error"]) == c["statistics"]["success_rate"],
                  "Study.plot(): %s at %s is %r, the cell says %r" % (c["controller"], c["inertia_error"],
                                                                     points.get(c["inertia_error"]),
                                                                     c["statistics"]["success_rate"]))
    check(os.path.isfile(os.path.join(one, "success.png")) or not shutil.which("gnuplot"), "no success.png")
    check(sorted(n for n in os.listdir(one)) == sorted(robustness.FILES if shutil.which("gnuplot") else
                                                       [f for f in robustness.FILES if f != "success.png"]),
          "unexpected files in the output: %r" % os.listdir(one))

    # --- runs.csv: every run of the grid once, each seed and initial state from its key ------------
    with open(os.path.join(one, "runs.csv"), newline="") as f:
        runs = list(csv.DictReader(f))
    check(len(runs) == 12, "runs.csv has %d rows, not 12" % len(runs))
    keys = [(r["controller"], float(r["inertia_error"]), int(r["run"])) for r in runs]
    check(keys == [(c, e, i) for c in ("pbvc", "pbsc") for e in (0.0, 0.3) for i in range(3)],
          "runs.csv is not in key order: %r" % keys)
    # Paired runs: run k at one error has the same seed (state, noise, plant) for both controllers.
    check(len({r["seed"] for r in runs}) == 6, "not 6 seeds for 2 errors x 3 runs: %r" % [r["seed"] for r in runs])
    for r in runs:
        twin = [t for t in runs if t["inertia_error"] == r["inertia_error"] and t["run"] == r["run"]]
        check(len({(t["seed"], t["q0"]) for t in twin}) == 1, "run %s: controllers not paired" % r["run"])
    q0 = list(coin.default_q0)
    for r in runs:
        seed = _study_grid.run_seed(7, "vertical_coin", r["controller"], float(r["inertia_error"]), int(r["run"]))
        check(int(r["seed"]) == seed, "run %r: seed %s, not %d" % (keys, r["seed"], seed))
        check(seed != _study_grid.run_seed(7, "vertical_coin", r["controller"], float(r["inertia_error"]),
                                           int(r["run"]), paired=False), "paired and unpaired seeds agree")
        drawn = [float(x) for x in r["q0"].split()]
        check(drawn == _study_grid.initial_configuration(q0, coin.ns, 0.1, 0.2, seed), "run %s: q0 not its draw" % r["seed"])
        check(all(abs(d - q) <= (0.1 if i < coin.ns else 0.2) for i, (d, q) in enumerate(zip(drawn, q0))),
              "run %s: q0 outside the box" % r["seed"])
        check(r["stop_phi"] != "", "run %s: no stop_phi" % r["seed"])


    def number(text):
        return None if text == "" else float(text)


    # The success rule, independently: converged, status ok, no fault, ϕs ≤ stop_phi, shape ≤ 5°;
    # and the first condition failed.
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
        check(r["failure"] == reason and (r["success"] == "1") == (reason == ""),
              "run %s: success %s, failure %r against the rule (%r)" % (r["seed"], r["success"], r["failure"], reason))
        if r["success"] == "1":
            check(r["t_stop"] != "", "run %s succeeded without a t_stop" % r["seed"])
    check(any(r["success"] == "1" for r in runs), "no run succeeded: the study checks nothing")

    # A run recomputed in this process gives the same row (no worker state); on the coin, where
    # Qsr ≡ 0, the adaptive PBVC of the same paired run is the PBVC run for run (docs/design.md).
    settings = robustness._settings([COIN], robustness._study_settings.from_keywords(dict(
        controllers=["pbvc"], errors=[0.3], runs=3, seed=7, error_option=error_option, t_final=12, batch_size=1)))
    last = [r for r in runs if r["controller"] == "pbvc" and r["inertia_error"] == "0.3" and r["run"] == "2"][0]
    for controller in ("pbvc", "adaptive-pbvc"):
        task = robustness._task(settings, COIN, b"", "vertical_coin", controller, 0.3, [2], None, 0.1)
        again = robustness._study_runs.run_one(coin, task, 2)
        check(repr(again["phi_s_final"]) == last["phi_s_final"] and str(again["seed"]) == last["seed"]
              and repr(again["t_stop"]) == last["t_stop"],
              "%s: the paired run repeated here differs: %r vs %r" % (controller, again["phi_s_final"],
                                                                     last["phi_s_final"]))

    # --- the aggregates, recomputed from runs.csv ---------------------------------------------------
    def percentile(values, q):
        v = sorted(values)
        return v[math.ceil(q * len(v)) - 1] if v else None


    def median(values):
        v = sorted(values)
        n = len(v)
        return None if n == 0 else (v[n // 2] if n % 2 else (v[n // 2 - 1] + v[n // 2]) / 2)


    def close(a, b):
        return (a is None and b is None) or (a is not None and b is not None and math.isclose(a, b, rel_tol=1e-12))


    with open(os.path.join(one, "cells.csv"), newline="") as f:
        cells = list(csv.DictReader(f))
    with open(os.path.join(one, "summary.json")) as f:
        summary = json.load(f)
    check(len(cells) == 4 and len(summary["cells"]) == 4, "not 4 cells")
    for cell, js in zip(cells, summary["cells"]):
        mine = [r for r in runs if r["controller"] == cell["controller"] and r["inertia_error"] == cell["inertia_error"]]
        ok = [r for r in mine if r["success"] == "1"]
        label = "%s %s" % (cell["controller"], cell["inertia_error"])
        st = js["statistics"]
        check(js["controller"] == cell["controller"] and js["inertia_error"] == float(cell["inertia_error"]),
              "%s: summary.json's cell is another" % label)
        check(int(cell["runs"]) == len(mine) == st["runs"] == 3, "%s: runs" % label)
        check(int(cell["successes"]) == len(ok) == st["successes"], "%s: successes" % label)
        check(close(float(cell["success_rate"]), len(ok) / len(mine)), "%s: success rate" % label)
        check(int(cell["converged"]) == sum(r["converged"] == "1" for r in mine), "%s: converged" % label)
        for column, reason in (("faults", "fault"), ("not_stopped", "not stopped"),
                               ("phi_s_above_stop_phi", "phi_s above stop_phi"), ("shape_error", "shape error")):
            count = sum(r["failure"] == reason for r in mine)
            check(int(cell[column]) == count == st["failures"][reason], "%s: %s" % (label, column))
        check(len(ok) + sum(st["failures"].values()) == len(mine), "%s: successes and failures do not add up" % label)
        times = [float(r["t_stop"]) for r in ok]
        check(close(number(cell["t_stop_median"]), median(times)) and close(st["t_stop"]["median"], median(times)),
              "%s: t_stop median" % label)
        check(close(number(cell["t_stop_p90"]), percentile(times, 0.9)), "%s: t_stop p90" % label)
        for key in ("error_s_final", "error_r_max"):
            values = [float(r[key]) for r in mine if r[key] != ""]
            check(close(number(cell[key + "_median"]), median(values)), "%s: %s median" % (label, key))
            check(close(number(cell[key + "_p90"]), percentile(values, 0.9)), "%s: %s p90" % (label, key))
            check(close(st[key]["p90"], percentile(values, 0.9)), "%s: summary %s p90" % (label, key))
        peaks = [[float(x) for x in r["peak_u"].split()] for r in mine]
        check(cell["inputs"].split() == list(coin.input_names), "%s: inputs" % label)
        for i, name in enumerate(coin.input_names):
            column = [p[i] for p in peaks]
            check(close(float(cell["peak_u_median"].split()[i]), median(column)), "%s: peak %s median" % (label, name))
            check(close(float(cell["peak_u_max"].split()[i]), max(column)), "%s: peak %s max" % (label, name))
            check(close(st["peak_u"][name]["max"], max(column)), "%s: summary peak %s max" % (label, name))
            check(max(column) <= 20 + 1e-9, "%s: %s beyond its 20 N m limit" % (label, name))
        # The coin's traction block: the cell's figures recomputed from the runs' own.
        ratios = [float(r["traction_peak_ratio"]) for r in mine if r["traction_peak_ratio"] != ""]
        fractions = [float(r["traction_exceeded_fraction"]) for r in mine]
        check(len(ratios) == len(mine) and all(x > 0 for x in ratios), "%s: traction peaks %r" % (label, ratios))
        check(all(0 <= f <= 1 for f in fractions), "%s: traction fractions %r" % (label, fractions))
        check(close(number(cell["traction_peak_ratio_max"]), max(ratios))
              and close(number(cell["traction_peak_ratio_median"]), median(ratios))
              and close(st["traction_peak_ratio"]["max"], max(ratios)), "%s: traction peak ratio" % label)
        check(close(number(cell["traction_exceeded_fraction_max"]), max(fractions)), "%s: traction fraction" % label)
    check(summary["settings"]["error_option"] == error_option and summary["settings"]["runs"] == 3
          and summary["settings"]["seed"] == 7 and "pcdgen robustness" in summary["settings"]["command"],
          "summary.json's settings: %r" % summary["settings"])

    # --- a hostile output directory name: an ordinary name, nothing run -----------------------------
    hostile = "o'brien\n$(touch PWNED) `touch PWNED2`;\"x"
    r = cli([COIN, "--controllers", "pbvc", "--errors", "0", "--runs", "1", "--t-final", "2", "--workers", "1", "-q",
             "--out", hostile], cwd=work)
    check(r.returncode == 0, "hostile --out: exit %d\n%s" % (r.returncode, r.stderr))
    check(os.path.isfile(os.path.join(work, hostile, "runs.csv")), "hostile --out: no runs.csv there")
    check(not any(os.path.exists(os.path.join(d, p)) for d in (work, SOURCE, os.getcwd()) for p in ("PWNED", "PWNED2")),
          "hostile --out: a command ran")
    check(not [n for n in os.listdir(os.path.join(work, hostile)) if n.startswith(".pcdgen")], "a temporary left behind")

    # --- bad options: a clear message, no output -----------------------------------------------------
    not_a_dir = os.path.join(work, "file")
    with open(not_a_dir, "w") as f:
        f.write("x")
    bad_spec = os.path.join(work, "bad.yaml")
    with open(COIN) as f:
        text = f.read()
    with open(bad_spec, "w") as f:
        f.write(text.replace("tau: {phi: u_roll, theta: u_steer}", "tau: {psi: u_roll, theta: u_steer}"))
    cases = [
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
    for i, (extra, code, message) in enumerate(cases):
        out = os.path.join(work, "bad%d" % i)
        r = cli([COIN, "--runs", "1", "--t-final", "1", "-q", "--out", out] + extra, cwd=work)
        check(r.returncode == code and message in r.stderr,
              "%r: exit %d (not %d), stderr %r (wanted %r)" % (extra, r.returncode, code, r.stderr, message))
        check(not os.path.exists(out), "%r: %s was made" % (extra, out))
    r = cli([COIN, "--runs", "1", "--out", not_a_dir, "-q"], cwd=work)
    check(r.returncode == 1 and "exists and is not a directory" in r.stderr, "--out a file: %r" % r.stderr)
    r = cli([bad_spec, "--runs", "1", "--out", os.path.join(work, "badspec"), "-q"], cwd=work)
    check(r.returncode == 1 and "'psi' is not a coordinate" in r.stderr and not os.path.exists(os.path.join(work, "badspec")),
          "a bad spec: exit %d, %r" % (r.returncode, r.stderr))
    r = cli([os.path.join(work, "missing.yaml"), "--runs", "1", "--out", os.path.join(work, "missing"), "-q"], cwd=work)
    check(r.returncode == 1 and "missing.yaml" in r.stderr, "a missing spec: exit %d, %r" % (r.returncode, r.stderr))
    # No interpreter with Dask: pcdgen says so (exit 3) and runs nothing.
    r = subprocess.run([PCDGEN, "robustness", COIN, "--out", os.path.join(work, "nopython")], cwd=work,
                       env=dict(os.environ, PCDGEN_PYTHON=os.path.join(work, "no-such-python")),
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    check(r.returncode == 3 and "no Python with Dask" in r.stderr and "python3-distributed" in r.stderr
          and not os.path.exists(os.path.join(work, "nopython")), "no python: exit %d, %r" % (r.returncode, r.stderr))
    try:
        robustness.run_study([COIN], controllers=["pbvc"], errors=[0.0], runs=1, out=os.path.join(work, "py"),
                             workers=-1)
        check(False, "workers=-1 accepted")
    except robustness.StudyError as e:
        check("workers" in str(e) and not os.path.exists(os.path.join(work, "py")), "workers=-1: %s" % e)

    # A spec with no parameter marked uncertain: left to their defaults, the error option becomes
    # param-spread and the Sec. IV-D controllers (which need uncertain parameters) are left out,
    # each said on stderr; asked for explicitly, inertia-error is an error that names the fix.
    with open(COIN) as f:
        coin_text = f.read()
    plain = coin_text.replace(", uncertain: 0.6}", "}")
    check(coin_text.count(", uncertain: 0.6}") == 3 and ", uncertain:" not in plain, "the coin still marks uncertain")
    # The rolling radius is a measured length: the parameter spread leaves it alone, and says so.
    rho_line = "description: rolling radius (the paper's r)}"
    check(plain.count(rho_line) == 1, "the coin's rho line changed")
    plain = plain.replace(rho_line, "description: rolling radius, spread: false}")
    plain_spec = os.path.join(work, "plain_coin.yaml")
    with open(plain_spec, "w") as f:
        f.write(plain.replace("system: vertical_coin", "system: plain_coin"))
    out = os.path.join(work, "plain")
    r = cli([plain_spec, "--runs", "1", "--errors", "0,0.1", "--t-final", "2", "--workers", "1", "--no-plot",
             "--out", out], cwd=work)
    check(r.returncode == 0, "defaults on a spec without uncertain parameters: exit %d, %r" % (r.returncode, r.stderr))
    if r.returncode == 0:
        with open(os.path.join(out, "summary.json")) as f:
            settings = json.load(f)["settings"]
        check(settings["error_option"] == "param_spread", "default error option %r" % settings["error_option"])
        check(settings["controllers"] == ["pbvc", "pbsc", "cancellation"],
              "default controllers %r" % settings["controllers"])
        check("--error-option param-spread" in r.stderr and "adaptive-pbvc is left out" in r.stderr,
              "the defaults are not said: %r" % r.stderr)
        check(settings["specs"][0]["spread_parameters"] == ["m", "J", "Ih"],
              "spread parameters %r" % settings["specs"][0]["spread_parameters"])
        check("--param-spread perturbs m, J, Ih; kept nominal (spread: false): rho" in r.stderr,
              "the study does not say what the spread perturbs: %r" % r.stderr)
    r = cli([plain_spec, "--runs", "1", "--errors", "0,0.1", "--t-final", "2", "--error-option", "inertia-error",
             "--controllers", "pbvc", "--out", os.path.join(work, "plain2"), "-q"], cwd=work)
    check(r.returncode == 1 and "uncertain: FRACTION" in r.stderr and "param-spread" in r.stderr
          and not os.path.exists(os.path.join(work, "plain2")), "explicit inertia-error: exit %d, %r" % (
              r.returncode, r.stderr))
    r = cli([plain_spec, "--runs", "1", "--errors", "0", "--t-final", "2", "--controllers", "adaptive-pbvc",
             "--out", os.path.join(work, "plain3"), "-q"], cwd=work)
    check(r.returncode == 1 and "every system refuses it" in r.stderr and "uncertain" in r.stderr,
          "explicit adaptive-pbvc: exit %d, %r" % (r.returncode, r.stderr))

    print("robustness study test: %.1f s" % (time.monotonic() - start))
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)
    print("all checks passed")


if __name__ == "__main__":
    main()
