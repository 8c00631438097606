"""The files of a robustness study: runs.csv, cells.csv, cells.md, summary.json and the plot of
success rate against parameter error (docs/robustness.md).

Everything is rendered in memory (the plot by gnuplot in a private temporary directory), then
installed into the output directory all together: each file goes to a temporary beside its final
target and is synced, and only when all are complete are they renamed into place, so an error or
an interrupt leaves the directory as it was. What each name in the directory is (a symbolic link,
a FIFO, a hard-linked file) is treated as the command line treats it (_study_targets). The output directory's name never reaches gnuplot or any
command: gnuplot draws into the temporary directory, by argument vector (no shell), and its script
is fixed text that reads the data file, the PNG and the titles as ARG strings, which gnuplot does
not parse again.
"""

import csv
import io
import json
import os
import shutil
import subprocess
import tempfile

from . import _study_targets

RUN_COLUMNS = ["system", "controller", "inertia_error", "run", "seed", "success", "failure", "converged", "status", "fault",
               "t_stop", "t_end", "phi_s_final", "stop_phi", "stop_phi_source", "error_s_final", "error_r_final",
               "error_r_max", "limited_fraction", "traction_exceeded_fraction", "traction_peak_ratio", "inputs", "peak_u",
               "peak_u_cmd", "q0"]
CELL_COLUMNS = ["system", "controller", "inertia_error", "runs", "successes", "success_rate", "converged", "faults",
                "not_stopped", "phi_s_above_stop_phi", "shape_error",
                "t_stop_median", "t_stop_p90", "error_s_final_median", "error_s_final_p90", "error_r_max_median",
                "error_r_max_p90", "phi_s_final_median", "limited_fraction_max", "traction_peak_ratio_median",
                "traction_peak_ratio_max", "traction_exceeded_fraction_max", "inputs", "peak_u_median", "peak_u_max",
                "not_applicable"]


def field(value):
    """A CSV field: numbers as the shortest text that reads back exactly, lists space-separated,
    booleans 1/0, a missing value empty."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return " ".join(field(v) if v is not None else "nan" for v in value)
    return str(value)


def _csv(columns, rows):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow([field(row[c]) for c in columns])
    return out.getvalue()


def runs_csv(rows):
    return _csv(RUN_COLUMNS, rows)


def cell_row(cell):
    s = cell["statistics"]
    return {
        "system": cell["system"], "controller": cell["controller"], "inertia_error": cell["inertia_error"],
        "runs": s["runs"], "successes": s["successes"], "success_rate": s["success_rate"],
        "converged": s["converged"], "faults": s["faults"], "not_stopped": s["failures"]["not stopped"],
        "phi_s_above_stop_phi": s["failures"]["phi_s above stop_phi"], "shape_error": s["failures"]["shape error"],
        "t_stop_median": s["t_stop"]["median"], "t_stop_p90": s["t_stop"]["p90"],
        "error_s_final_median": s["error_s_final"]["median"], "error_s_final_p90": s["error_s_final"]["p90"],
        "error_r_max_median": s["error_r_max"]["median"], "error_r_max_p90": s["error_r_max"]["p90"],
        "phi_s_final_median": s["phi_s_final"]["median"], "limited_fraction_max": s["limited_fraction_max"],
        "traction_peak_ratio_median": (s.get("traction_peak_ratio") or {}).get("median"),
        "traction_peak_ratio_max": (s.get("traction_peak_ratio") or {}).get("max"),
        "traction_exceeded_fraction_max": s.get("traction_exceeded_fraction_max"),
        "inputs": list(s["peak_u"]),
        "peak_u_median": [p["median"] for p in s["peak_u"].values()],
        "peak_u_max": [p["max"] for p in s["peak_u"].values()],
        "not_applicable": cell.get("not_applicable"),
    }


def cells_csv(cells):
    return _csv(CELL_COLUMNS, [cell_row(c) for c in cells])


def _g(x, digits=3):
    return "–" if x is None else "%.*g" % (digits, x)


def cells_markdown(cells, settings):
    """A table per system, as docs/robustness.md shows them: times beside the inputs' peaks."""
    lines = ["# Robustness study: %s" % ", ".join(settings["systems"]), "",
             "Produced by `%s`; the settings are in summary.json. Success: converged, ϕs ≤ stop_phi at the end "
             "and the final shape error ≤ %.4g (docs/robustness.md)." % (settings["command"],
                                                                       settings["shape_tolerance"]), ""]
    for system in settings["systems"]:
        mine = [c for c in cells if c["system"] == system]
        inputs = next((list(c["statistics"]["peak_u"]) for c in mine if c["statistics"]["peak_u"]), [])
        lines += ["## %s" % system, "",
                  "| controller | error | success | t_stop median / p90 [s] | error_s median / p90 | "
                  "shape error median / p90 | peak \\|u\\| median / max (%s) | limited | "
                  "traction: peak \\|F\\|/μN median / max, beyond μN | failures |" % ", ".join(inputs),
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for c in mine:
            s = c["statistics"]
            if "not_applicable" in c:
                lines.append("| %s | %g %% | not applicable | – | – | – | – | – | – | %s |" % (
                    c["controller"], 100 * c["inertia_error"], c["not_applicable"].replace("|", "\\|")))
                continue
            peaks = "; ".join("%s / %s" % (_g(p["median"]), _g(p["max"])) for p in s["peak_u"].values())
            why = ", ".join("%s %d" % (k, v) for k, v in s["failures"].items() if v) or "–"
            ratio = s.get("traction_peak_ratio")
            traction = "–" if ratio is None else "%s / %s, %.1f %%" % (
                _g(ratio["median"]), _g(ratio["max"]), 100 * (s.get("traction_exceeded_fraction_max") or 0.0))
            lines.append("| %s | %g %% | %d/%d (%.0f %%) | %s / %s | %s / %s | %s / %s | %s | %.0f %% | %s | %s |" % (
                c["controller"], 100 * c["inertia_error"], s["successes"], s["runs"], 100 * s["success_rate"],
                _g(s["t_stop"]["median"]), _g(s["t_stop"]["p90"]), _g(s["error_s_final"]["median"]),
                _g(s["error_s_final"]["p90"]), _g(s["error_r_max"]["median"]), _g(s["error_r_max"]["p90"]), peaks,
                100 * s["limited_fraction_max"], traction, why))
        lines.append("")
    return "\n".join(lines)


def summary_json(summary):
    return json.dumps(summary, indent=2, sort_keys=True, allow_nan=False) + "\n"


# Fixed text: the titles are ARG strings (system names, controller names), never pasted in.
PLOT_SCRIPT = r"""# pcdgen robustness: success rate against parameter error, one panel per system.
# ARG1 data file, ARG2 PNG, ARG3 the systems (words), ARG4 the controllers (words), ARG5 the x label.
n = words(ARG3)
m = words(ARG4)
set terminal pngcairo size 580*n+60,460 font ',10'
set output ARG2
set termoption noenhanced
set datafile separator ','
set datafile missing 'NaN'
set multiplot layout 1,n title 'success rate against parameter error (docs/robustness.md)'
set xlabel ARG5
set ylabel 'success rate [%]'
set yrange [-3:103]
set offsets graph 0.03, graph 0.03, 0, 0
set grid
set key outside right top vertical
# Controllers with the same rates would hide one another: each is drawn thinner, with its own dash
# and smaller points of its own shape over the ones before it, so every line stays visible.
points = '6 5 8 9 4 13'
do for [p=1:n] {
  set title word(ARG3, p)
  plot for [c=1:m] ARG1 index (p-1) using 1:(column(c+1)) with linespoints \
    lw (m + 2 - c) dt c pt (0 + word(points, 1 + (c - 1) % 6)) pointsize (2.4 - 1.4 * (c - 1) / (m > 1 ? m - 1 : 1)) \
    title word(ARG4, c)
}
unset multiplot
"""


def plot_data(cells, systems, controllers, errors):
    """One block per system (separated by two blank lines, gnuplot's index): the error in % and the
    success rate in % of each controller."""
    rate = {(c["system"], c["controller"], c["inertia_error"]): c["statistics"]["success_rate"] for c in cells}
    blocks = []
    for system in systems:
        lines = ["# %s: error %%, then %s" % (system, " ".join(controllers))]
        for e in errors:
            lines.append(",".join(["%.10g" % (100 * e)] + [
                "NaN" if rate[(system, c, e)] is None else "%.10g" % (100 * rate[(system, c, e)]) for c in controllers]))
        blocks.append("\n".join(lines) + "\n")
    return "\n\n".join(blocks)


def draw_plot(cells, systems, controllers, errors, x_label):
    """The PNG's bytes, or (None, why) when gnuplot is missing or fails; never raises for that."""
    gnuplot = shutil.which("gnuplot")
    if gnuplot is None:
        return None, "gnuplot is not installed"
    work = tempfile.mkdtemp(prefix="pcdgen-robustness-plot-")
    try:
        script, data, png = (os.path.join(work, n) for n in ("plot.gp", "success.csv", "success.png"))
        with open(script, "w", encoding="utf-8") as f:
            f.write(PLOT_SCRIPT)
        with open(data, "w", encoding="utf-8") as f:
            f.write(plot_data(cells, systems, controllers, errors))
        argv = [gnuplot, "-c", script, data, png, " ".join(systems), " ".join(controllers), x_label]
        r = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, timeout=120)
        message = r.stderr.decode("utf-8", "replace").strip().replace("\n", " ")
        if r.returncode != 0:
            return None, "gnuplot failed: " + (message or "exit %d" % r.returncode)
        if not os.path.isfile(png) or os.path.getsize(png) == 0:
            return None, "gnuplot drew nothing" + (": " + message if message else "")
        with open(png, "rb") as f:
            return f.read(), None
    except (OSError, subprocess.TimeoutExpired) as e:
        return None, "gnuplot failed: %s" % e
    finally:
        shutil.rmtree(work, ignore_errors=True)


def check_output_directory(out, names=()):
    """Refuses, before anything runs, an output directory that cannot be made or written, and an
    output name in it that pcdgen does not write to (_study_targets: the command line's rules)."""
    if os.path.lexists(out):
        if not os.path.isdir(out):
            raise OutputError("%s: error: the output directory exists and is not a directory" % out)
        if not os.access(out, os.W_OK | os.X_OK):
            raise OutputError("%s: error: the output directory is not writable" % out)
        try:
            targets = _study_targets.resolve_all([os.path.join(out, n) for n in names])
        except _study_targets.TargetError as e:
            raise OutputError(str(e))
        for t in targets:
            if t.kind == "replace" and not os.access(t.directory, os.W_OK | os.X_OK):
                raise OutputError("%s: error: directory %s is not writable" % (t.path, t.directory))
        return
    p = os.path.abspath(out)
    while not os.path.lexists(p) and os.path.dirname(p) != p:
        p = os.path.dirname(p)
    # The nearest existing ancestor is where the directory will be made: a file there (out =
    # file/sub) is no directory.
    if not os.path.isdir(p):
        raise OutputError("%s: error: cannot make the output directory: %s is not a directory" % (out, p))
    if not os.access(p, os.W_OK | os.X_OK):
        raise OutputError("%s: error: cannot make the output directory: %s is not writable" % (out, p))


class OutputError(Exception):
    """The output directory or one of its files cannot be written."""


def _write_all(fd, content):
    view = memoryview(content)
    while view:
        view = view[os.write(fd, view):]


def install(out, files):
    """Writes {name: bytes} into the directory `out` all together, each name as the command line
    would write it (_study_targets): every replaced file to a temporary beside its final target,
    synced; then the devices and FIFOs written in place; then all temporaries renamed into place.
    Nothing named is left, and no file replaced, on an error before the renames."""
    check_output_directory(out)
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise OutputError("%s: error: cannot make the output directory: %s" % (out, e.strerror or e))
    try:
        targets = _study_targets.resolve_all([os.path.join(out, name) for name in files])
    except _study_targets.TargetError as e:
        raise OutputError(str(e))
    contents = list(files.values())
    temporaries = []
    current = out
    try:
        for t, content in zip(targets, contents):
            if t.kind != "replace":
                continue
            current = t.path
            fd, temporary = tempfile.mkstemp(prefix=".pcdgen-robustness-", suffix=".tmp", dir=t.directory)
            temporaries.append((temporary, os.path.join(t.directory, t.name)))
            try:
                _write_all(fd, content)
                os.fsync(fd)
                # A replaced file keeps its permission bits (as root, its owner too); a new one gets
                # 0666 less the umask, as a file the command line makes.
                os.fchmod(fd, t.mode if t.mode is not None else 0o666 & ~_umask())
                if t.uid is not None and os.geteuid() == 0:
                    os.fchown(fd, t.uid, t.gid)
            finally:
                os.close(fd)
        # In place, after every temporary is complete and before any rename (cannot be undone).
        for t, content in zip(targets, contents):
            current = t.path
            if t.kind == "in_place":
                fd = os.open(t.open_path, os.O_WRONLY | os.O_NOCTTY | os.O_CLOEXEC)
                try:
                    _write_all(fd, content)
                finally:
                    os.close(fd)
            elif t.kind == "descriptor":
                _write_all(t.fd, content)
        current = out
        for temporary, target in temporaries:
            os.replace(temporary, target)
        temporaries = []
    except OSError as e:
        raise OutputError("%s: error: cannot write the results: %s" % (current, e.strerror or e))
    finally:
        for temporary, _ in temporaries:
            try:
                os.remove(temporary)
            except OSError:
                pass


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask
