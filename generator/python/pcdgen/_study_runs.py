"""One batch of a robustness study's runs, as a Dask worker runs it (docs/robustness.md).

A task carries the spec's bytes, not its path, so a worker on another machine needs the pcdgen
package, the command line ($PCDGEN) and a compiler, but not the user's files. The worker compiles
the spec once per process (pcdgen.compile: cached on disk by content hash, lock-protected, so the
workers of one machine build it once) and runs each run of the batch with its own seed.
"""

import hashlib
import os
import shutil
import tempfile

from . import _build, _study_grid

_loaded = {}  # (spec hash, build_dir) -> the extension module, per worker process


def load_system(spec_name, spec_bytes, build_dir):
    """The compiled system of these spec bytes. The spec is written under its own file name into
    a private temporary directory (the generated header's stamp names the file), compiled, and the
    directory removed; the module stays cached on disk and in this process."""
    key = (hashlib.sha256(spec_bytes).hexdigest(), build_dir)
    if key not in _loaded:
        work = tempfile.mkdtemp(prefix="pcdgen-robustness-spec-")
        try:
            path = os.path.join(work, os.path.basename(spec_name) or "spec.yaml")
            with open(path, "wb") as f:
                f.write(spec_bytes)
            _loaded[key] = _build.compile(path, build_dir)
        finally:
            shutil.rmtree(work, ignore_errors=True)
    return _loaded[key]


def simulate_options(task, seed, q0, n):
    """The keyword arguments of one run's simulate(): the study's common options, the run's seed,
    initial state and, above zero, its parameter error."""
    options = dict(task["options"])
    options.update(controller=task["controller"], seed=seed, q0=q0, dq0=[0.0] * n)
    if task["error"] > 0:
        options[task["error_option"]] = task["error"]
    return options


def _finite_or_none(x):
    return None if x is None or x != x or x in (float("inf"), float("-inf")) else float(x)


def run_one(system, task, run):
    seed = _study_grid.run_seed(task["study_seed"], system.name, task["controller"], task["error"], run,
                                task["paired"])
    q0 = _study_grid.initial_configuration(system.default_q0, system.ns, task["box_s"], task["box_r"], seed)
    # The study judges runs by their summary; the clearance (a pcdgen process per run) is not asked.
    result = system.simulate(clearance=False, **simulate_options(task, seed, q0, system.n))
    s = result["summary"]
    inputs = s.get("inputs") or []
    fault = s.get("fault")
    reported = s.get("stop_phi")
    traction = s.get("traction") if isinstance(s.get("traction"), dict) else None
    return {
        "system": system.name,
        "controller": task["controller"],
        "inertia_error": float(task["error"]),
        "run": run,
        "seed": seed,
        "q0": q0,
        "converged": bool(s.get("converged")),
        "status": s.get("status", ""),
        "fault": fault.get("kind", "") if isinstance(fault, dict) else "",
        "t_stop": _finite_or_none(s.get("t_stop")),
        "t_end": _finite_or_none(s.get("t_end")),
        "phi_s_final": _finite_or_none(s.get("phi_s_final")),
        "stop_phi": float(reported) if reported is not None else task["stop_phi_fallback"],
        "stop_phi_source": "summary" if reported is not None else "spec",
        "error_s_final": _finite_or_none(s.get("error_s_final")),
        "error_r_final": _finite_or_none(s.get("error_r_final")),
        "error_r_max": _finite_or_none(s.get("error_r_max")),
        "inputs": [i["name"] for i in inputs],
        "peak_u": [_finite_or_none(i.get("peak_u")) for i in inputs],
        "peak_u_cmd": [_finite_or_none(i.get("peak_u_cmd")) for i in inputs],
        "limited_fraction": max([i.get("limited_fraction", 0.0) for i in inputs] or [0.0]),
        # The spec's traction block (None without one): the fraction of samples where a contact
        # needed more than μN, and the largest |F|/(μN) (None when infinite: N ≤ 0).
        "traction_exceeded_fraction": _finite_or_none(traction.get("exceeded_fraction")) if traction else None,
        "traction_peak_ratio": _finite_or_none(traction.get("peak_ratio")) if traction else None,
    }


def run_batch(task):
    """The rows of the runs task["runs"] (run indices) of one cell; a Dask task."""
    system = load_system(task["spec_name"], task["spec_bytes"], task["build_dir"])
    return [run_one(system, task, run) for run in task["runs"]]
