"""The grid of a robustness study and what each of its runs draws (docs/robustness.md).

A run is named by its key (system, controller, inertia error, run index). Everything random about
it (the initial state in the box around q0, the measurement noise, the sign of each parameter
error) comes from one seed derived from the study seed and that key by SHA-256, so a run is the
same whichever worker runs it and in whatever order, on any machine and any NumPy version: the
initial-state draw is made from the hash too, not from a library generator whose stream may change.

By default the controller is left out of the seed (paired runs, common random numbers): run k of
every controller at one error starts from the same state, sees the same noise and drives the same
perturbed plant, so the controllers are compared like for like and a difference between two of
them is theirs, not the draw's (on the coin, where Qsr ≡ 0, the adaptive PBVC then reproduces the
PBVC run for run). `paired=False` puts the controller into the key.
"""

import hashlib
import re
import struct

CONTROLLERS = ("pbvc", "pbsc", "adaptive-pbvc", "robust-pbsc", "cancellation")
ERRORS = (0.0, 0.1, 0.2, 0.3, 0.5)
ERROR_OPTIONS = ("inertia_error", "param_spread")
# Controller names go into file names, CSV fields and gnuplot titles: the simulator's spelling only.
_CONTROLLER_NAME = re.compile(r"^[a-z][a-z0-9-]{0,31}$")

# The controllers whose stopping rule is PBVC's (ε2 = control.pbvc.stop.phi); the others are PBSC's
# (δo = control.pbsc.stop.phi). Used only when the summary has no stop_phi.
PBVC_SUPERVISED = ("pbvc", "adaptive-pbvc", "cancellation")


def valid_controller_name(name):
    return bool(_CONTROLLER_NAME.match(name))


def number_text(x):
    """A float as the shortest text that reads back exactly (the form used in keys and CSVs)."""
    return repr(float(x))


def run_key_text(study_seed, system, controller, error, run, paired=True):
    # "*" for the controller of paired runs: no controller name can be "*".
    return "pcdgen-robustness-1|%d|%s|%s|%s|%d" % (study_seed, system, "*" if paired else controller,
                                                   number_text(error), run)


def run_seed(study_seed, system, controller, error, run, paired=True):
    """The run's seed, 1 … 2³² − 1 (the simulator's --seed is an unsigned 32-bit number)."""
    digest = hashlib.sha256(run_key_text(study_seed, system, controller, error, run, paired).encode()).digest()
    return struct.unpack(">Q", digest[:8])[0] % 0xFFFFFFFF + 1


def _unit(seed, i):
    # A uniform number in [-1, 1) from the seed and the coordinate index, 53 bits of a hash.
    digest = hashlib.sha256(b"q0|%d|%d" % (seed, i)).digest()
    return 2.0 * (struct.unpack(">Q", digest[:8])[0] >> 11) / float(1 << 53) - 1.0


def initial_configuration(q0, ns, box_s, box_r, seed):
    """q0 plus a uniform draw in ±box_s for each s coordinate and ±box_r for each r coordinate
    (velocities are zero, which every constraint admits), as `simulate --monte-carlo` does."""
    return [float(q) + (box_s if i < ns else box_r) * _unit(seed, i) for i, q in enumerate(q0)]


def cells(systems, controllers, errors):
    """The cells in study order: systems as given, then controllers, then errors."""
    return [(system, controller, float(error)) for system in systems for controller in controllers for error in errors]


def sort_key(row, systems, controllers, errors):
    """The order of runs.csv: the study order of the cell, then the run index, so the output never
    depends on the order in which results came back."""
    return (systems.index(row["system"]), controllers.index(row["controller"]),
            [float(e) for e in errors].index(float(row["inertia_error"])), row["run"])


def batches(runs, batch_size):
    """Run indices 0 … runs-1 cut into consecutive batches of at most batch_size."""
    return [list(range(start, min(start + batch_size, runs))) for start in range(0, runs, batch_size)]
