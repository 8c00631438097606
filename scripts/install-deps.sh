#!/usr/bin/env bash
# Installs pcdgen's build and test dependencies from Debian 12 packages. Idempotent: when every
# package is already installed it does nothing (so `make test` stays fast on a warm machine).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libginac-dev libcln-dev          # symbolics
  libeigen3-dev                    # fixed-size numerics
  coinor-libipopt-dev              # optimisation (controllability design)
  libnlopt-cxx-dev                 # derivative-free optimisation of gains (generator/tune, `pcdgen tune`)
  singular libsingular4-dev        # Gröbner bases: exact singular sets (analysis/zero_set.cpp)
  libfmt-dev                       # formatting
  libssl-dev                       # SHA-256 content hash: OpenSSL libcrypto EVP (generator/io/content_hash.cpp)
  liburdfdom-dev liburdfdom-tools libtinyxml-dev  # `pcdgen import-urdf` (generator/urdf); check_urdf for the shipped URDF (tests/urdf)
  libyaml-cpp-dev                  # spec files
  libcli11-dev                     # command line
  nlohmann-json3-dev               # JSON reports
  libkainjow-mustache-dev          # code templates
  libgtest-dev libgmock-dev        # tests
  libbenchmark-dev                 # benchmarks
  gnuplot-nox                      # plots
  python3                          # mutation corpus (tests/fuzz)
  python3-pytest                   # the Python tests (tests/python, run by ctest; docs/testing.md)
  clang libclang-rt-14-dev         # sanitized build and libFuzzer (.ci/run, docs/testing.md)
  clang-format                     # the format check (scripts/check_format.sh, .ci/run)
  pybind11-dev python3-pybind11    # the Python module (generator/python, runtime/pcdgen/python_binding.hpp)
  python3-dev python3-numpy        # Python.h for the compiled extension; simulate() returns NumPy arrays
  python3-distributed              # Dask's scheduler and workers: `pcdgen robustness` (docs/robustness.md)
  python3-cryptography             # the TLS certificate of the study's local Dask cluster (Security.temporary)
  python3-yaml                     # the robustness study reads a spec's stop level when a summary lacks it
  python3-jsonschema               # docs/spec.schema.json checked against every spec (tests/python/spec_schema_test.py)
  python3-matplotlib               # run.plot() of a simulate() result (generator/python/pcdgen/_run.py)
  python3-tqdm                     # progress bars that also show in Jupyter (generator/python/pcdgen/_progress.py)
  python3-nbconvert python3-ipykernel   # the example notebook, executed by its test (examples/notebook)
  libmujoco-dev                    # the MuJoCo plant: pcdgen simulate --plant mujoco (docs/physics.md)
  python3-venv python3-pip python3-setuptools python3-wheel   # pip install . of the Python package, offline (pyproject.toml)
  chromium python3-websocket       # the run viewer's test in a headless browser over DevTools (tests/python/viewer_test.py)
)

source "$(dirname "$0")/install-packages.sh"
install_packages install-deps "${packages[@]}"
