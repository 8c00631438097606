"""pcdgen from Python (docs/python.md).

    import pcdgen
    report = pcdgen.analyse("systems/vertical_coin.yaml")        # the JSON report as a dict
    files = pcdgen.generate("systems/vertical_coin.yaml", "gen")  # the files written
    coin = pcdgen.compile("systems/vertical_coin.yaml")           # a loaded extension module
    run = coin.simulate(controller="pbsc", t_final=20)            # NumPy arrays and "summary"
    run.plot()                                                    # a matplotlib Figure of the run

analyse and generate run the pcdgen command line ($PCDGEN, else build/pcdgen of the source tree,
else <install prefix>/bin/pcdgen, else PATH; docs/python.md, "Where the package finds its parts");
compile also needs a C++20 compiler, pybind11, NumPy and Eigen (scripts/install-deps.sh installs them).
"""

from ._build import CacheError, CompileError, SpecFileError, compile, default_cache_root
from ._cli import CliError, Diagnostic, PcdgenError, analyse, analyze, generate
from ._locations import LocationError
from ._run import Run

__all__ = ["analyse", "analyze", "generate", "compile", "default_cache_root", "PcdgenError", "CliError",
           "CompileError", "CacheError", "SpecFileError", "LocationError", "Diagnostic", "Run"]
