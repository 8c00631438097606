"""The robustness study's settings, stated once (docs/robustness.md, Settings).

Each field of Settings carries, in its metadata, its command-line option, its help, how the
option's text is parsed and how its value is checked. The command line's parser, run_study's
keywords, the checks and the line that reruns the study are all read from these fields, so a new
setting is one field here. A malformed option is a usage error (argparse, exit 2); a value out of
its range is a StudyError, from the command line and from Python alike.
"""

import argparse
import dataclasses
import math
import shlex

from . import _cli, _study_cluster, _study_grid


class StudyError(_cli.PcdgenError):
    """A study that cannot run as asked: a bad setting, a spec a controller rejects, an output
    directory that cannot be written. Nothing has been written."""


# ----------------------------------------------------------------------------------------------
# Parsing an option's text (usage errors) and checking a value (StudyError)


def _parse_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("expected a number, got %r" % text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError("expected a finite number, got %r" % text)
    return value


def _parse_list(convert, what):
    def parse(text):
        try:
            values = [convert(w.strip()) for w in text.split(",") if w.strip()]
        except ValueError:  # an element's own ArgumentTypeError says which element
            raise argparse.ArgumentTypeError("expected a comma-separated list of %s, got %r" % (what, text))
        if not values:
            raise argparse.ArgumentTypeError("expected a comma-separated list of %s, got %r" % (what, text))
        return values
    return parse


def _whole(largest, smallest=1):
    def check(name, value):
        if isinstance(value, bool) or not isinstance(value, int) or not smallest <= value <= largest:
            raise StudyError("%s must be a whole number from %d to %s, got %r"
                             % (name, smallest, "2^63 - 1" if largest == 2 ** 63 - 1 else largest, value))
        return value
    return check


def _number(positive=False, optional=False):
    def check(name, value):
        if value is None and optional:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise StudyError("%s must be a finite number, got %r" % (name, value))
        if value < 0 or (positive and value == 0):
            raise StudyError("%s must be %s, got %r" % (name, "positive" if positive else "at least 0", value))
        return float(value)
    return check


def _controllers(name, value):
    if value is None:
        return None  # those the specs admit, chosen once they are compiled
    value = [value] if isinstance(value, str) else list(value)
    if not value:
        raise StudyError("no controller given")
    for c in value:
        if not isinstance(c, str) or not _study_grid.valid_controller_name(c):
            raise StudyError("%r is not a controller name (lower-case letters, digits and '-')" % (c,))
    if len(set(value)) != len(value):
        raise StudyError("a controller is named twice in %s" % ",".join(value))
    return value


def _errors(name, value):
    check = _number()
    value = [check("an inertia error", e) for e in value]
    if not value:
        raise StudyError("no parameter error given")
    if any(e >= 1 for e in value):
        raise StudyError("a parameter error must be below 1 (100 %%), got %s" % max(value))
    if len(set(value)) != len(value):
        raise StudyError("a parameter error is named twice")
    return sorted(value)


def _error_option(name, value):
    if value is not None and value not in _study_grid.ERROR_OPTIONS:
        raise StudyError("error_option is %s, not %r" % (" or ".join(_study_grid.ERROR_OPTIONS), value))
    return value


def _workers(name, value):
    if value is None:
        return None
    # More worker processes than cores only cost memory (each holds an interpreter and the
    # compiled systems: 1000 took 7.3 GB) and gain nothing, the runs being CPU-bound.
    cores = _study_cluster.usable_cores()
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= cores:
        raise StudyError("workers must be a whole number from 1 to %d (the cores this process may use), got %r"
                         % (cores, value))
    return value


def _scheduler(name, value):
    if value is None:
        return None
    try:
        _study_cluster.check_scheduler_address(value)
    except _study_cluster.ClusterError as e:
        raise StudyError(str(e))
    return value


def _flag(name, value):
    return bool(value)


# ----------------------------------------------------------------------------------------------
# The fields


def _setting(default, option, help, check, parse=None, metavar=None, rerun=True, text=None, inverted=False):
    """A field: `option` its command-line flag (`inverted`: a store_false flag such as --unpaired),
    `parse` the option text's conversion, `check` (name, value) -> the value to use, `rerun` whether
    the rerun line states it, `text` how it is written there (default: the shortest exact form)."""
    return dataclasses.field(default=default, metadata=dict(option=option, help=help, check=check, parse=parse,
                                                            metavar=metavar, rerun=rerun, text=text,
                                                            inverted=inverted))


def _number_text(x):
    return _study_grid.number_text(x)  # the shortest text that reads back exactly


@dataclasses.dataclass(frozen=True)
class Settings:
    controllers: object = _setting(
        None, "--controllers", "comma-separated (default: those of %s that some spec admits)"
        % ",".join(_study_grid.CONTROLLERS), _controllers, _parse_list(str, "controller names"), "LIST",
        text=",".join)
    errors: object = _setting(
        _study_grid.ERRORS, "--errors", "parameter errors as fractions, comma-separated (default: %s)"
        % ",".join("%g" % e for e in _study_grid.ERRORS), _errors, _parse_list(_parse_float, "numbers"), "LIST",
        text=lambda v: ",".join(_number_text(e) for e in v))
    error_option: object = _setting(
        None, "--error-option", "how the error is applied: --inertia-error X (the uncertain inertial parameters "
        "x (1 +- X)) or --param-spread X (every parameter not marked spread: false, x (1 + U(-X, X))) (default: "
        "inertia-error when every spec marks parameters uncertain, else param-spread)", _error_option,
        text=lambda v: v.replace("_", "-"))
    runs: int = _setting(100, "--runs", "runs per cell (default %(default)s)", _whole(10 ** 7), int, "N")
    seed: int = _setting(1, "--seed", "the study seed (default %(default)s)", _whole(2 ** 63 - 1, 0), int, "N")
    box_s: float = _setting(0.1, "--box-s", "initial s uniform in q0 +- this, per coordinate (default %(default)s)",
                            _number(), _parse_float, "X")
    box_r: float = _setting(0.2, "--box-r", "initial r uniform in q0 +- this, per coordinate (default %(default)s)",
                            _number(), _parse_float, "X")
    # 0.1 mm of position noise (1 σ), as systems/wmr_experiment3.yaml's motion capture; 0.1° of heading.
    noise_s: float = _setting(1e-4, "--noise-s", "Gaussian sigma of the measured s (default %(default)s)",
                              _number(), _parse_float, "SIGMA")
    noise_r: float = _setting(1.745e-3, "--noise-r", "Gaussian sigma of the measured r (default %(default)s)",
                              _number(), _parse_float, "SIGMA")
    velocity_filter: float = _setting(
        20.0, "--velocity-filter", "low-pass cut-off [Hz] on the differentiated poses (default %(default)s)",
        _number(), _parse_float, "HZ")
    t_final: object = _setting(None, "--t-final", "simulated time [s] (default: the spec's)",
                               _number(positive=True, optional=True), _parse_float, "T")
    dt: object = _setting(None, "--dt", "integration step [s] (default: the spec's)",
                          _number(positive=True, optional=True), _parse_float, "H")
    rate: object = _setting(None, "--rate", "control rate [Hz] (default: the spec's)",
                            _number(positive=True, optional=True), _parse_float, "HZ")
    shape_tolerance: float = _setting(
        0.0873, "--shape-tol", "success: final max |r_i - r_d,i| at most this (default %(default)s rad = 5 deg)",
        _number(positive=True), _parse_float, "X")
    paired: bool = _setting(
        True, "--unpaired", "the controller in each run's seed: controllers get different draws (default: paired, "
        "run k of every controller has the same initial state, noise and plant)", _flag, inverted=True)
    # How the runs are spread: none of these changes a result, so the rerun line leaves them out.
    batch_size: int = _setting(20, "--batch-size", "runs per Dask task (default %(default)s)", _whole(10 ** 6), int,
                               "N", rerun=False)
    workers: object = _setting(None, "--workers", "worker processes of the local cluster (default: all cores)",
                               _workers, int, "N", rerun=False)
    scheduler: object = _setting(None, "--scheduler", "use the Dask cluster at ADDRESS (tcp://host:8786)",
                                 _scheduler, None, "ADDRESS", rerun=False)

    def __post_init__(self):
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, f.metadata["check"](f.name, getattr(self, f.name)))
        if self.workers is not None and self.scheduler is not None:
            raise StudyError("give workers (a local cluster) or scheduler (an existing one), not both")


NAMES = tuple(f.name for f in dataclasses.fields(Settings))
DEFAULTS = {f.name: f.default for f in dataclasses.fields(Settings)}


def from_keywords(keywords):
    """Settings from run_study's keywords; an unknown keyword is a TypeError, as for any function."""
    unknown = sorted(set(keywords) - set(NAMES))
    if unknown:
        raise TypeError("run_study() got an unexpected keyword argument %r" % unknown[0])
    return Settings(**keywords)


def add_arguments(p):
    """Every setting's option, on the argparse parser `p`, with dest = the field's name."""
    for f in dataclasses.fields(Settings):
        m = f.metadata
        if m["inverted"]:
            p.add_argument(m["option"], dest=f.name, action="store_false", help=m["help"])
        elif f.name == "error_option":
            p.add_argument(m["option"], dest=f.name, choices=[o.replace("_", "-") for o in _study_grid.ERROR_OPTIONS],
                           type=lambda text: text, help=m["help"])
        else:
            default = list(f.default) if isinstance(f.default, tuple) else f.default
            p.add_argument(m["option"], dest=f.name, metavar=m["metavar"], type=m["parse"], default=default,
                           help=m["help"])


def rerun_words(s, specs, error_option):
    """The command line that reruns the study: every setting that changes a result, in field order,
    each number in the shortest form that reads back exactly; `error_option` the one chosen."""
    words = ["pcdgen", "robustness"] + list(specs)
    for f in dataclasses.fields(Settings):
        m = f.metadata
        value = error_option if f.name == "error_option" else getattr(s, f.name)
        if not m["rerun"] or value is None:
            continue
        if m["inverted"]:
            if not value:
                words.append(m["option"])
            continue
        text = m["text"] or (lambda v: _number_text(v) if isinstance(v, float) else str(v))
        words += [m["option"], text(value)]
    return words


def rerun_command(s, specs, error_option, controllers):
    """rerun_words with the controllers the study ran (those the specs admit when none were given)."""
    return " ".join(shlex.quote(w) for w in rerun_words(dataclasses.replace(s, controllers=list(controllers))
                                                        if controllers is not None else s, specs, error_option))
