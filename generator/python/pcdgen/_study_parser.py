"""The command line of the robustness study (`pcdgen robustness`, `python3 -m pcdgen.robustness`):
its options, their defaults and the parsing of numbers and lists (docs/robustness.md, Settings).
A malformed value is a usage error (exit 2); the values' ranges are checked by the study itself."""

import argparse
import math
import os


def _list(convert, what):
    def parse(text):
        try:
            values = [convert(w.strip()) for w in text.split(",") if w.strip()]
        except ValueError:
            raise argparse.ArgumentTypeError("expected a comma-separated list of %s, got %r" % (what, text))
        if not values:
            raise argparse.ArgumentTypeError("expected a comma-separated list of %s, got %r" % (what, text))
        return values
    return parse


def _float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("expected a number, got %r" % text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError("expected a finite number, got %r" % text)
    return value


def _directory(text):
    # `-` is standard output for every file option; a directory option cannot be it (cli.md).
    if not text:
        raise argparse.ArgumentTypeError("an output directory name must not be empty")
    if text == "-":
        raise argparse.ArgumentTypeError("'-' (standard output) cannot be a directory: write ./- for a directory named -")
    return text


def parser(defaults):
    p = argparse.ArgumentParser(
        prog="pcdgen robustness",
        description="Monte Carlo robustness study on Dask: specs x controllers x parameter errors x runs "
                    "(docs/robustness.md).")
    d = defaults
    p.add_argument("specs", nargs="+", metavar="SPEC", help="spec files (YAML)")
    p.add_argument("--controllers", metavar="LIST", type=_list(str, "controller names"),
                   help="comma-separated (default: those of %s that some spec admits)" % ",".join(d["controllers"]))
    p.add_argument("--errors", metavar="LIST", type=_list(_float, "numbers"), default=list(d["errors"]),
                   help="parameter errors as fractions, comma-separated (default: %s)"
                        % ",".join("%g" % e for e in d["errors"]))
    p.add_argument("--error-option", choices=["inertia-error", "param-spread"],
                   help="how the error is applied: --inertia-error X (the uncertain inertial parameters x (1 +- X)) "
                        "or --param-spread X (every parameter x (1 + U(-X, X))) (default: inertia-error when every "
                        "spec marks parameters uncertain, else param-spread)")
    p.add_argument("--runs", metavar="N", type=int, default=d["runs"], help="runs per cell (default %(default)s)")
    p.add_argument("--seed", metavar="N", type=int, default=d["seed"], help="the study seed (default %(default)s)")
    p.add_argument("--box-s", metavar="X", type=_float, default=d["box_s"],
                   help="initial s uniform in q0 +- this, per coordinate (default %(default)s)")
    p.add_argument("--box-r", metavar="X", type=_float, default=d["box_r"],
                   help="initial r uniform in q0 +- this, per coordinate (default %(default)s)")
    p.add_argument("--noise-s", metavar="SIGMA", type=_float, default=d["noise_s"],
                   help="Gaussian sigma of the measured s (default %(default)s)")
    p.add_argument("--noise-r", metavar="SIGMA", type=_float, default=d["noise_r"],
                   help="Gaussian sigma of the measured r (default %(default)s)")
    p.add_argument("--velocity-filter", metavar="HZ", type=_float, default=d["velocity_filter"],
                   help="low-pass cut-off [Hz] on the differentiated poses (default %(default)s)")
    p.add_argument("--t-final", metavar="T", type=_float, help="simulated time [s] (default: the spec's)")
    p.add_argument("--dt", metavar="H", type=_float, help="integration step [s] (default: the spec's)")
    p.add_argument("--rate", metavar="HZ", type=_float, help="control rate [Hz] (default: the spec's)")
    p.add_argument("--shape-tol", metavar="X", type=_float, default=d["shape_tolerance"],
                   help="success: final max |r_i - r_d,i| at most this (default %(default)s rad = 5 deg)")
    p.add_argument("--unpaired", action="store_true",
                   help="the controller in each run's seed: controllers get different draws (default: paired, "
                        "run k of every controller has the same initial state, noise and plant)")
    p.add_argument("--batch-size", metavar="N", type=int, default=d["batch_size"],
                   help="runs per Dask task (default %(default)s)")
    p.add_argument("--workers", metavar="N", type=int, help="worker processes of the local cluster (default: all cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="use the Dask cluster at ADDRESS (tcp://host:8786)")
    p.add_argument("--out", metavar="DIR", type=_directory, default=os.path.join("out", "robustness"),
                   help="output directory (default %(default)s)")
    p.add_argument("--build-dir", metavar="DIR", type=_directory, help="cache of compiled systems (default: pcdgen.default_cache_root())")
    p.add_argument("--no-plot", action="store_true", help="skip success.png")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    return p
