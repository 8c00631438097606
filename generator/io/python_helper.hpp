#pragma once
// The Python side of pcdgen's Dask commands (`pcdgen robustness`, `pcdgen tune --dask`): an
// interpreter that has Dask, and the environment its processes need to import the package and
// to find this binary.
#include <string>

namespace pcdgen {

// $PCDGEN_PYTHON, else the first of python3 (PATH) and Debian's /usr/bin/python3 that imports
// `probe` without error: scripts/install-deps.sh installs into Debian's python3, which a python3
// earlier on PATH (pyenv's, a virtualenv's) may not see. Empty when none does; `why` says what was
// tried.
std::string find_python(const std::string& probe, std::string& why);

// For the children (they inherit pcdgen's environment): PYTHONSAFEPATH=1, so that `python -m` and
// Dask's worker processes do not put the working directory, where a stray or planted pcdgen/,
// numpy.py or dask.py would shadow the real ones, first on sys.path; the package's directory first
// on PYTHONPATH; and PCDGEN, this binary. Call it before any other thread runs.
void prepare_python_environment();

}  // namespace pcdgen
