"""The success rule of a robustness run and the statistics of a cell (docs/robustness.md).

A run succeeds when what the controller claims is true at the end:
  1. it converged: the stopping rule fired and no status or fault was raised;
  2. ϕs(final) ≤ stop_phi, the level ε2 (PBSC: δo) that the stopping rule certifies, taken from
     the run's summary (the spec's control.<pbvc|pbsc>.stop.phi when the summary has none);
  3. the largest final shape error max_i |r_i − r_d,i| (wrapped for angles) ≤ the shape
     tolerance, 5° by default (a heading, in radians; for a length such as the hopping robot's
     leg, the same number in metres).
The old Monte Carlo's rule, a fixed 2 cm on the distance from the minimisers of ϕs, judged every
run a failure, because the specs' stopping level sets (ϕs ≤ 0.1 on the coin) reach further than
2 cm: a run that stops where its rule says it may was counted as failed. Here the controller is
held to its own certificate, and metres and radians are never added.

Percentiles are nearest-rank (p90 = the ⌈0.9 n⌉-th smallest), the median the mean of the two
middle values of an even sample, as runtime/pcdgen/monte_carlo.hpp computes them; values that are
missing (a quantity the run could not establish) are left out and counted.
"""

import math


FAILURES = ("fault", "not stopped", "phi_s above stop_phi", "shape error")


def failure(row, shape_tolerance):
    """The first condition of the success rule that the run fails, as one of FAILURES; "" if none:
    a fault or a status that is not ok, the stopping rule never fired, ϕs(final) above stop_phi,
    the final shape error above the tolerance (or a value the run could not establish)."""
    if row["fault"] or row["status"] != "ok":
        return "fault"
    if not row["converged"]:
        return "not stopped"
    phi, stop_phi, shape = row["phi_s_final"], row["stop_phi"], row["error_r_max"]
    if phi is None or stop_phi is None or not phi <= stop_phi:
        return "phi_s above stop_phi"
    if shape is None or not shape <= shape_tolerance:
        return "shape error"
    return ""


def success(row, shape_tolerance):
    """The success rule above, for one run's row."""
    return failure(row, shape_tolerance) == ""


def distribution(values):
    """{median, p90, max, count, missing} of a sample; None for the statistics of an empty one."""
    finite = sorted(v for v in values if v is not None and math.isfinite(v))
    missing = len(values) - len(finite)
    n = len(finite)
    if n == 0:
        return {"median": None, "p90": None, "max": None, "count": 0, "missing": missing}
    median = finite[n // 2] if n % 2 else 0.5 * (finite[n // 2 - 1] + finite[n // 2])
    p90 = finite[int(math.ceil(0.9 * n)) - 1]
    return {"median": median, "p90": p90, "max": finite[-1], "count": n, "missing": missing}


def cell_statistics(rows):
    """The aggregates of one cell's runs (all of one system, controller and error), in run order.

    The convergence time is over the successful runs (an unsuccessful run has no time to report);
    the final errors over all runs; the inputs' peaks over all runs, per input in its own units."""
    n = len(rows)
    successes = [r for r in rows if r["success"]]
    inputs = rows[0]["inputs"] if rows else []
    peaks = {}
    for i, name in enumerate(inputs):
        d = distribution([r["peak_u"][i] for r in rows])
        peaks[name] = {"median": d["median"], "max": d["max"]}
    return {
        "runs": n,
        "successes": len(successes),
        "success_rate": len(successes) / n if n else None,
        "converged": sum(1 for r in rows if r["converged"]),
        "faults": sum(1 for r in rows if r["failure"] == "fault"),  # a fault or a status that is not ok
        "failures": {why: sum(1 for r in rows if r["failure"] == why) for why in FAILURES},
        "t_stop": distribution([r["t_stop"] for r in successes]),
        "error_s_final": distribution([r["error_s_final"] for r in rows]),
        "error_r_max": distribution([r["error_r_max"] for r in rows]),
        "phi_s_final": distribution([r["phi_s_final"] for r in rows]),
        "peak_u": peaks,
        "limited_fraction_max": max([r["limited_fraction"] for r in rows] or [0.0]),
        # Traction (None for a spec without a traction block): the runs' peak |F|/(μN) and the
        # largest fraction of samples beyond μN.
        "traction_peak_ratio": distribution([r.get("traction_peak_ratio") for r in rows])
        if any(r.get("traction_exceeded_fraction") is not None for r in rows) else None,
        "traction_exceeded_fraction_max": max([r["traction_exceeded_fraction"] for r in rows
                                               if r.get("traction_exceeded_fraction") is not None], default=None),
    }
