"""The robustness study (docs/robustness.md) on Dask: specs × controllers × parameter errors ×
runs, each run from its own initial state and measurement noise (docs/robustness.md).

    import pcdgen.robustness
    result = pcdgen.robustness.run_study(["systems/vertical_coin.yaml"], runs=50, out="out/robustness")
    result["summary"]["cells"][0]["statistics"]["success_rate"]

    python3 -m pcdgen.robustness systems/vertical_coin.yaml --runs 50 --out out/robustness
    pcdgen robustness systems/vertical_coin.yaml --runs 50 --out out/robustness   # the same

The runs are Dask tasks (a batch of one cell's runs each) on a LocalCluster of worker processes,
one per core unless `workers` says otherwise, or on an existing cluster (`scheduler`). Every run's
randomness comes from a seed derived from the study seed and the run's key (_study_grid), and the
results are sorted by that key before anything is aggregated or written, so the files are the
same whatever the number of workers and whatever order the results come back in.
"""

import dataclasses
import hashlib
import inspect
import os
import signal
import sys
import uuid

from . import (_build, _cli, _compiler, _progress, _study_cluster, _study_grid, _study_output, _study_parser,
               _study_result, _study_runs, _study_settings, _study_signals, _study_stats)
from ._study_settings import StudyError  # noqa: F401  (pcdgen.robustness.StudyError, documented)

DEFAULTS = _study_settings.DEFAULTS  # every setting's default, by its run_study keyword
FILES = ("runs.csv", "cells.csv", "cells.md", "summary.json", "success.png")
_X_LABELS = {"inertia_error": "inertia parameter error [%]", "param_spread": "parameter spread [%]"}
# Samples of one run, each way of counting them: the integration steps (t_final / dt) and the
# control periods (t_final × rate), whose rows simulate() allocates. 1e8 steps is about an hour of
# one core for the coin; beyond, a typo (1e20 for 20) would run for ever or overflow the count.
MAX_SAMPLES = 1e8


# ----------------------------------------------------------------------------------------------
# Settings (_study_settings: each one's option, check and rerun text)


def _settings(specs, settings):
    """The study's settings as the dict the rest of the study reads, from `settings` (a checked
    _study_settings.Settings) and the specs."""
    if isinstance(specs, (str, bytes, os.PathLike)):
        specs = [specs]
    specs = [os.fspath(x) for x in specs]
    if not specs:
        raise StudyError("no spec given")
    s = {f.name: getattr(settings, f.name) for f in dataclasses.fields(settings)}
    # None: the controllers and the error option the specs admit, chosen once they are compiled.
    s.update(specs=specs, settings=settings, controllers_given=settings.controllers is not None,
             error_option_given=settings.error_option is not None)
    if s["controllers"] is None:
        s["controllers"] = list(_study_grid.CONTROLLERS)
    # What can be counted before compiling; the spec's own values are checked in _prepare.
    _check_samples("pcdgen robustness", s["t_final"], s["dt"], s["rate"], None)
    return s


def _check_samples(where, t_final, dt, rate, defaults):
    """Refuses a run of more than MAX_SAMPLES integration steps or control periods. `defaults` is a
    compiled module's default_settings, for the values the study leaves to the spec (None: check
    only what is given)."""
    d = defaults or {}
    t = t_final if t_final is not None else d.get("t_final")
    h = dt if dt is not None else d.get("dt")
    period = 1.0 / rate if rate is not None else d.get("control_period")
    def name(option, value, given):
        return "%s %g" % (option, value) if given else "the spec's %s %g" % (option.lstrip("-").replace("-", "_"), value)
    counts = []
    if t is not None and h is not None:
        counts.append((t / h, "%s / %s gives" % (name("--t-final", t, t_final is not None), name("--dt", h, dt is not None)),
                       "integration steps"))
    if t is not None and period is not None:
        counts.append((t / period, "%s at %s gives" % (name("--t-final", t, t_final is not None),
                                                       name("--rate", 1.0 / period, rate is not None)
                                                       if rate is not None else "the spec's control period %g" % period),
                       "control periods"))
    if h is not None and period is not None:  # _probe runs two control periods
        counts.append((2 * period / h, "two control periods of %g s at %s give" % (period, name("--dt", h, dt is not None)),
                       "integration steps"))
    for count, what, unit in counts:
        if not count <= MAX_SAMPLES:
            raise StudyError("%s: error: %s %.3g %s per run, more than the limit of %.0e"
                             % (where, what, count, unit, MAX_SAMPLES))


def _simulator_options(s):
    """simulate()'s options common to every run (the per-run ones are in _study_runs)."""
    options = {}
    for key in ("t_final", "dt", "rate"):
        if s[key] is not None:
            options[key] = s[key]
    # Each realism value given turns realism on (Sec. V-D: measured poses, differentiated velocities).
    for key in ("noise_s", "noise_r", "velocity_filter"):
        if s[key] > 0:
            options[key] = s[key]
    return options


def rerun_command(s):
    """The command line that reruns the study (docs/robustness.md): every setting that changes a
    result, with the controllers and the error option the study used."""
    return _study_settings.rerun_command(s["settings"], s["specs"], s["error_option"], s["controllers"])


# ----------------------------------------------------------------------------------------------
# Before any run: each spec compiled here, each controller and the largest error tried on it


def _spec_stop_phi(spec_path, controller):
    """ε2 (PBVC) or δo (PBSC) from the spec, for a summary without stop_phi: control.<pbvc|pbsc>.
    stop.phi, default 1e-2 as the generated code's (docs/spec-format.md)."""
    import yaml  # only needed for this fallback

    with open(spec_path, encoding="utf-8") as f:
        spec = yaml.safe_load(f) or {}
    block = "pbvc" if controller in _study_grid.PBVC_SUPERVISED else "pbsc"
    value = (((spec.get("control") or {}).get(block) or {}).get("stop") or {}).get("phi", 1e-2)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise StudyError("%s: error: control.%s.stop.phi is %r, not a number" % (spec_path, block, value))


def _probe(module, s, path, spec_bytes, controller, error, build_dir):
    """Two control periods of `controller` at `error` on the compiled system: its summary, or the
    simulator's ValueError (an unknown controller, one the system lacks, an option it refuses)."""
    task = _task(s, path, spec_bytes, module.name, controller, error, None, build_dir)
    options = _study_runs.simulate_options(task, 1, list(module.default_q0), module.n)
    period = 1.0 / s["rate"] if s["rate"] else module.default_settings["control_period"]
    options["t_final"] = 2 * period
    return module.simulate(**options)["summary"]


def _prepare(s, build_dir, quiet):
    """Compiles every spec in this process (errors surface here, with the spec's own messages) and
    runs each controller briefly on each system, nominal and with the largest error, so that what
    a system does not take is known before the study starts:
      - without an error option given, inertia_error when every spec marks parameters uncertain,
        else param_spread (said on standard error);
      - a controller that a system refuses at the nominal parameters (the Sec. IV-D controllers
        need structure that, e.g., the hopping robot lacks) is left out of that system's cells,
        which are reported as not applicable with the simulator's reason; a controller that every
        system refuses is left out of the study when the controllers were not given (said on
        standard error), and is an error when they were (a misspelt name, a Sec. IV-D controller
        on specs without uncertain parameters);
      - a system that refuses the error option is an error naming the fix."""
    note = (lambda text: None) if quiet else (lambda text: print("pcdgen robustness: note: " + text, file=sys.stderr))
    compiled = []
    for path in s["specs"]:
        with open(path, "rb") as f:
            spec_bytes = f.read()
        if not quiet:
            print("pcdgen robustness: compiling %s" % path, file=sys.stderr)
        module = _build.compile(path, build_dir)
        _check_samples(path, s["t_final"], s["dt"], s["rate"], module.default_settings)
        if any(module.name == other.name for _, _, other in compiled):
            raise StudyError("%s: error: the system %s is named by two specs of the study" % (path, module.name))
        compiled.append((path, spec_bytes, module))
    if not s["error_option_given"]:
        without = [path for path, _, module in compiled if not list(module.uncertain_parameter_names)]
        s["error_option"] = "param_spread" if without else "inertia_error"
        note("parameter errors applied as --error-option %s (%s)" % (
            s["error_option"].replace("_", "-"),
            "no parameter is marked uncertain in " + ", ".join(without) if without
            else "every spec marks its inertial parameters uncertain"))
    if s["error_option"] == "param_spread":
        # Say what the spread changes: g or a measured length perturbed unsaid would be a study
        # of another robot (the spec marks such parameters `spread: false`).
        for path, _, module in compiled:
            kept = [p for p in module.parameter_names if p not in list(module.spread_parameter_names)]
            note("%s: --param-spread perturbs %s; kept nominal (spread: false): %s" % (
                path, ", ".join(module.spread_parameter_names) or "no parameter", ", ".join(kept) or "none"))
    systems = []
    refused = {c: [] for c in s["controllers"]}
    for path, spec_bytes, module in compiled:
        stop_phi, not_applicable = {}, {}
        for controller in s["controllers"]:
            try:
                probe = _probe(module, s, path, spec_bytes, controller, 0.0, build_dir)
            except ValueError as e:
                not_applicable[controller] = str(e)
                refused[controller].append("%s: %s" % (path, e))
                continue
            if max(s["errors"]) > 0:
                try:
                    probe = _probe(module, s, path, spec_bytes, controller, max(s["errors"]), build_dir)
                except ValueError as e:
                    fix = (" (mark the spec's inertial parameters `uncertain: FRACTION`, docs/spec-format.md, or "
                           "use --error-option param-spread)" if s["error_option"] == "inertia_error" else "")
                    raise StudyError("%s: error: %s with %s = %g: %s%s" % (path, controller, s["error_option"],
                                                                           max(s["errors"]), e, fix))
            reported = probe.get("stop_phi")
            stop_phi[controller] = float(reported) if reported is not None else _spec_stop_phi(path, controller)
        systems.append({"path": path, "bytes": spec_bytes, "system": module.name, "stop_phi": stop_phi,
                        "not_applicable": not_applicable, "sha256": hashlib.sha256(spec_bytes).hexdigest(),
                        "inputs": list(module.input_names),
                        "spread_parameters": (list(module.spread_parameter_names)
                                              if s["error_option"] == "param_spread" else [])})
    for controller, reasons in refused.items():
        if len(reasons) < len(systems):
            continue
        if s["controllers_given"]:
            hint = (" (the Sec. IV-D controllers need parameters marked `uncertain` in the spec)"
                    if controller in ("adaptive-pbvc", "robust-pbsc") else "")
            raise StudyError("controller %s: every system refuses it: %s%s" % (controller, "; ".join(reasons), hint))
        s["controllers"].remove(controller)
        for x in systems:
            del x["not_applicable"][controller]
        note("%s is left out: every system refuses it (%s)" % (controller, "; ".join(reasons)))
    if not s["controllers"]:
        raise StudyError("every system refuses every controller")
    for x in systems:
        for controller, reason in x["not_applicable"].items():
            note("%s is left out for %s: %s" % (controller, x["system"], reason))
    return systems


def _task(s, path, spec_bytes, system, controller, error, runs, build_dir, stop_phi=None):
    return {"spec_name": os.path.basename(path), "spec_bytes": spec_bytes, "build_dir": build_dir,
            "system": system, "controller": controller, "error": error, "error_option": s["error_option"],
            "runs": runs, "study_seed": s["seed"], "box_s": s["box_s"], "box_r": s["box_r"],
            "options": _simulator_options(s), "stop_phi_fallback": stop_phi, "paired": s["paired"]}


# ----------------------------------------------------------------------------------------------
# Dask


def _run_tasks(tasks, s, quiet, client=None):
    token = uuid.uuid4().hex[:12]  # keys unique on a shared scheduler
    rows = []
    if client is not None:  # the caller's: its cluster, its security, left running
        _gather(client, tasks, token, rows, quiet)
        return rows
    try:
        with _study_cluster.client(s["workers"], s["scheduler"]) as own:
            _gather(own, tasks, token, rows, quiet)
    except _study_cluster.ClusterError as e:  # raised before any task ran
        raise StudyError(str(e))
    return rows


def _check_client(client, workers, scheduler):
    """A caller's Dask client, instead of a LocalCluster per call: a distributed.Client, and not
    together with `workers` or `scheduler` (which say how to make one)."""
    if client is None:
        return
    from dask import distributed

    if not isinstance(client, distributed.Client):
        raise StudyError("client: not a dask.distributed.Client (got %s)" % type(client).__name__)
    if workers is not None or scheduler is not None:
        raise StudyError("client: give either a client or workers/scheduler, not both")
    if client.status != "running":
        raise StudyError("client: the Dask client is not running (status %r)" % client.status)


def _gather(client, tasks, token, rows, quiet):
    """Submits the tasks and appends their rows as they complete; a task's exception ends it."""
    from dask import distributed

    futures = [client.submit(_study_runs.run_batch, t, key="pcdgen-robustness-%s-%d" % (token, i), pure=False)
               for i, t in enumerate(tasks)]
    bar = _progress.progress(sum(len(t["runs"]) for t in tasks), "pcdgen robustness", enabled=not quiet)
    try:
        for future in distributed.as_completed(futures):
            batch = future.result()
            rows.extend(batch)
            bar.advance(len(batch))
    finally:
        bar.close()
        client.cancel(futures)


# ----------------------------------------------------------------------------------------------
# The study


def run_study(specs, *, out=None, build_dir=None, plot=True, quiet=False, client=None, **settings):
    """Runs the study and, when `out` is given, writes runs.csv, cells.csv, cells.md, summary.json and
    success.png there (all or nothing). Returns {"summary": the summary.json content, "runs": the
    runs' rows in key order, "files": the paths written}, a Study whose plot() draws the success
    rates. `controllers` and `error_option` left None are what the specs admit (see _prepare).
    `client`: an existing dask.distributed.Client to run on (not closed), instead of a LocalCluster
    per call; the runs' results do not depend on it. Raises StudyError for bad settings, CliError
    or CompileError for a spec that cannot be compiled; nothing is written then."""
    s = _settings(specs, _study_settings.from_keywords(settings))
    _check_client(client, s["workers"], s["scheduler"])
    if out is not None:
        out = os.fspath(out)
        if out == "":
            raise StudyError("the output directory name is empty")
        # Before the first run, not after the last: a directory that cannot be made or written, or
        # an output name there that the command line would refuse (a hard link, a socket...).
        try:
            _study_output.check_output_directory(out, FILES if plot else FILES[:-1])
        except _study_output.OutputError as e:
            raise StudyError(str(e))
    if s["scheduler"] is not None:
        try:
            _study_cluster.check_scheduler(s["scheduler"])
        except _study_cluster.ClusterError as e:
            raise StudyError(str(e))
    build_dir = os.path.abspath(os.fspath(build_dir)) if build_dir is not None else None
    systems = _prepare(s, build_dir, quiet)
    names = [x["system"] for x in systems]

    tasks = []
    for x in systems:
        for controller in s["controllers"]:
            if controller in x["not_applicable"]:
                continue
            for error in s["errors"]:
                for batch in _study_grid.batches(s["runs"], s["batch_size"]):
                    tasks.append(_task(s, x["path"], x["bytes"], x["system"], controller, error, batch, build_dir,
                                       x["stop_phi"][controller]))
    rows = _run_tasks(tasks, s, quiet, client)
    for row in rows:
        row["failure"] = _study_stats.failure(row, s["shape_tolerance"])
        row["success"] = row["failure"] == ""
    rows.sort(key=lambda r: _study_grid.sort_key(r, names, s["controllers"], s["errors"]))

    cells = []
    for system, controller, error in _study_grid.cells(names, s["controllers"], s["errors"]):
        mine = [r for r in rows if r["system"] == system and r["controller"] == controller
                and r["inertia_error"] == error]
        cell = {"system": system, "controller": controller, "inertia_error": error,
                "statistics": _study_stats.cell_statistics(mine)}
        reason = systems[names.index(system)]["not_applicable"].get(controller)
        if reason is not None:
            cell["not_applicable"] = reason  # no runs: the system refuses the controller
        cells.append(cell)
    settings = {key: s[key] for key in ("controllers", "errors", "runs", "seed", "error_option", "box_s", "box_r",
                                        "noise_s", "noise_r", "velocity_filter", "t_final", "dt", "rate",
                                        "shape_tolerance", "paired")}
    # Not the batch size, the workers or the scheduler: how the runs were spread changes no result.
    settings.update(systems=names, command=rerun_command(s),
                    specs=[{"path": x["path"], "system": x["system"], "sha256": x["sha256"],
                            "stop_phi": x["stop_phi"], "not_applicable": x["not_applicable"],
                            "inputs": x["inputs"], "spread_parameters": x["spread_parameters"]} for x in systems],
                    seeds="run seed = 1 + (first 8 bytes of SHA-256('pcdgen-robustness-1|<seed>|<system>|"
                          "<controller>|<error>|<run>') mod (2^32 - 1)), <controller> '*' for paired runs; "
                          "initial state from SHA-256 of the run seed",
                    success_rule="converged (stop fired, status ok, no fault) and phi_s_final <= stop_phi and "
                                 "error_r_max <= shape_tolerance",
                    statistics="t_stop over successful runs; errors and peak inputs over all runs; nearest-rank p90")
    summary = {"settings": settings, "cells": cells}

    files = []
    if out is not None:
        contents = {"runs.csv": _study_output.runs_csv(rows).encode(),
                    "cells.csv": _study_output.cells_csv(cells).encode(),
                    "cells.md": _study_output.cells_markdown(cells, settings).encode(),
                    "summary.json": _study_output.summary_json(summary).encode()}
        if plot:
            png, why = _study_output.draw_plot(cells, names, s["controllers"], s["errors"],
                                               _X_LABELS[s["error_option"]])
            if png is None:
                print("pcdgen robustness: warning: no plot: %s" % why, file=sys.stderr)
            else:
                contents["success.png"] = png
        try:
            _study_output.install(out, contents)
        except _study_output.OutputError as e:
            raise StudyError(str(e))
        files = [os.path.join(out, name) for name in contents]
    return _study_result.Study(summary=summary, runs=rows, files=files)


run_study.__signature__ = inspect.Signature(
    [inspect.Parameter("specs", inspect.Parameter.POSITIONAL_OR_KEYWORD)]
    + [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=DEFAULTS[name])
       for name in _study_settings.NAMES]
    + [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default)
       for name, default in (("out", None), ("build_dir", None), ("plot", True), ("quiet", False), ("client", None))])


# ----------------------------------------------------------------------------------------------
# Command line


def parser():
    return _study_parser.parser()


def main(argv=None):
    _study_signals.install()
    p = parser()
    a = p.parse_args(argv)
    if a.out == "":
        p.error("--out: the output directory name must not be empty")
    try:
        settings = {name: getattr(a, name) for name in _study_settings.NAMES}
        if settings["error_option"] is not None:
            settings["error_option"] = settings["error_option"].replace("-", "_")
        result = run_study(a.specs, out=a.out, build_dir=a.build_dir, plot=not a.no_plot, quiet=a.quiet, **settings)
    except StudyError as e:
        print("pcdgen robustness: error: %s" % e if ": error: " not in str(e) else str(e), file=sys.stderr)
        return 1
    except _cli.CliError as e:
        print(str(e), file=sys.stderr)
        return 1
    except OSError as e:  # a spec that cannot be read
        print("%s: error: %s" % (e.filename or "pcdgen robustness", e.strerror or e), file=sys.stderr)
        return 1
    except _compiler.NoSpaceError as e:  # a full disk: the machine's state, exit 1 as the CLI's output errors
        print("pcdgen robustness: error: %s" % e, file=sys.stderr)
        return 1
    except _cli.PcdgenError as e:  # the compiler failed, an unsafe build directory
        print("pcdgen robustness: error: %s" % e, file=sys.stderr)
        return 3
    except KeyboardInterrupt as e:
        signum = e.signum if isinstance(e, _study_signals.Terminated) else signal.SIGINT
        print("pcdgen robustness: interrupted by %s; nothing written" % signal.Signals(signum).name, file=sys.stderr)
        return 128 + signum
    for cell in result["summary"]["cells"]:
        st = cell["statistics"]
        if "not_applicable" in cell:
            print("%s %s error %g%%: not applicable" % (cell["system"], cell["controller"],
                                                         100 * cell["inertia_error"]))
            continue
        t = st["t_stop"]
        print("%s %s error %g%%: success %d/%d, t_stop median %s s, p90 %s s" % (
            cell["system"], cell["controller"], 100 * cell["inertia_error"], st["successes"], st["runs"],
            "%.3g" % t["median"] if t["median"] is not None else "-", "%.3g" % t["p90"] if t["p90"] is not None else "-"))
    for path in result["files"]:
        print("wrote %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
