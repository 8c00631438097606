"""The command line of the robustness study (`pcdgen robustness`, `python3 -m pcdgen.robustness`):
the settings' options come from their fields (_study_settings); the others say where the files go.
A malformed value is a usage error (exit 2); the values' ranges are checked by the study itself."""

import argparse
import os

from . import _study_settings


def _directory(text):
    # `-` is standard output for every file option; a directory option cannot be it (cli.md).
    if not text:
        raise argparse.ArgumentTypeError("an output directory name must not be empty")
    if text == "-":
        raise argparse.ArgumentTypeError("'-' (standard output) cannot be a directory: write ./- for a directory named -")
    return text


def parser():
    p = argparse.ArgumentParser(
        prog="pcdgen robustness",
        description="Monte Carlo robustness study on Dask: specs x controllers x parameter errors x runs "
                    "(docs/robustness.md).")
    p.add_argument("specs", nargs="+", metavar="SPEC", help="spec files (YAML)")
    _study_settings.add_arguments(p)  # every setting of the study, from its field
    p.add_argument("--out", metavar="DIR", type=_directory, default=os.path.join("out", "robustness"),
                   help="output directory (default %(default)s)")
    p.add_argument("--build-dir", metavar="DIR", type=_directory, help="cache of compiled systems (default: pcdgen.default_cache_root())")
    p.add_argument("--no-plot", action="store_true", help="skip success.png")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    return p
