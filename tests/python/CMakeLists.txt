# The Python tests: pytest modules (Debian python3-pytest; docs/testing.md, "The Python tests"), each
# file one ctest test run by `python3 -m pytest -q -p no:cacheprovider FILE`. A test whose optional
# dependency is missing skips, and a file whose every test skipped exits 77 (conftest.py), which
# SKIP_RETURN_CODE reports as "Skipped".
#
# The interpreter of each is the first of python3 (PATH) and /usr/bin/python3 that has pytest and
# the file's dependencies: scripts/install-deps.sh puts them in Debian's python3, which a python3
# earlier on PATH (pyenv's, a virtualenv's) may not see. With none, the test runs on python3 and
# skips (exit 77), or fails when that python3 has no pytest.
# pcdgen_test_python(VAR IMPORTS CANDIDATES...): VAR is the first candidate interpreter that can
# run `import pytest` and IMPORTS (a line of Python), else python3.
function(pcdgen_test_python var imports)
  set(chosen python3)
  foreach(candidate ${ARGN})
    execute_process(COMMAND ${candidate} -c "import pytest; ${imports}" RESULT_VARIABLE found OUTPUT_QUIET ERROR_QUIET)
    if(found EQUAL 0)
      set(chosen ${candidate})
      break()
    endif()
  endforeach()
  set(${var} ${chosen} PARENT_SCOPE)
endfunction()

execute_process(COMMAND python3 -c "import pytest" RESULT_VARIABLE pytest_on_path OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND /usr/bin/python3 -c "import pytest" RESULT_VARIABLE pytest_in_debian OUTPUT_QUIET ERROR_QUIET)
if(NOT pytest_on_path EQUAL 0 AND NOT pytest_in_debian EQUAL 0)
  message(WARNING "No python3 with pytest: the Python tests will fail (scripts/install-deps.sh installs python3-pytest)")
endif()
set(PCDGEN_PYTEST -m pytest -q -p no:cacheprovider)

# The Python module (generator/python/pcdgen), end to end: compile the vertical
# coin and a hostile-name spec, simulate, compare with the CLI simulator's CSV and summary.
pcdgen_test_python(PCDGEN_TEST_PYTHON "import numpy, pybind11" python3 /usr/bin/python3)

add_test(NAME python_module
  COMMAND ${PCDGEN_TEST_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/pcdgen_module_test.py)
set_tests_properties(python_module PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCDGEN_TEST_PREBUILT=${PCDGEN_TEST_PREBUILT}"
  SKIP_RETURN_CODE 77
  FIXTURES_REQUIRED coin_simulator
  TIMEOUT 300)

# simulate(plant="mujoco") (runtime/pcdgen/python_mujoco.hpp) against `pcdgen simulate --plant mujoco`
# on the same spec: the coin's samples, t_stop and MuJoCo summary, and the CLI's errors. Compiles the
# coin's module, a module without a plant block and one CLI simulator (about a minute on 2 cores).
add_test(NAME python_mujoco
  COMMAND ${PCDGEN_TEST_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_module_test.py)
set_tests_properties(python_mujoco PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 600)

# simulate() on a spec with control.obstacles returns the command line's clearance (pcdgen clearance):
# the arrays against the distances from the spec's discs, and the summary's least values.
pcdgen_test_python(PCDGEN_YAML_PYTHON "import numpy, pybind11, yaml" python3 /usr/bin/python3)
add_test(NAME python_clearance
  COMMAND ${PCDGEN_YAML_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/clearance_module_test.py)
set_tests_properties(python_clearance PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300)

# scripts/mjcf_wmr_team.py's rotor inertia (armature J_r·G²) and efficiency (η on the motor line).
pcdgen_test_python(PCDGEN_PLAIN_PYTHON "" python3 /usr/bin/python3)
add_test(NAME mjcf_team_script
  COMMAND ${PCDGEN_PLAIN_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/mjcf_team_script_test.py)
set_tests_properties(mjcf_team_script PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  TIMEOUT 60)

# compile()'s build cache (generator/python/pcdgen/_cache.py): private directories, damaged or
# swapped modules rebuilt and never imported, the spec's hashed bytes compiled, bad input, the key,
# SIGINT/SIGTERM during a compile. One real compile; the rest copy it through a stand-in compiler.
add_test(NAME python_build_cache
  COMMAND ${PCDGEN_TEST_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/build_cache_test.py)
set_tests_properties(python_build_cache PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300)

# The robustness study on Dask (generator/python/pcdgen/robustness.py, docs/robustness.md): one
# worker against a two-worker cluster, the aggregates against runs.csv, a hostile --out, bad options.
# Its interpreter must also have Dask (python3-distributed); without, the test skips (exit 77).
# It takes 155-290 s on 2 cores (a coin compile and two clusters' start-up): the timeout leaves room.
pcdgen_test_python(PCDGEN_STUDY_PYTHON "import numpy, pybind11; from dask import distributed" python3 /usr/bin/python3)

add_test(NAME robustness_study
  COMMAND ${PCDGEN_STUDY_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/robustness_test.py)
set_tests_properties(robustness_study PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCDGEN_PYTHON=${PCDGEN_STUDY_PYTHON}"
  SKIP_RETURN_CODE 77
  TIMEOUT 600)

# The study's local Dask cluster admits only the study: every port it listens on refuses a plain
# tcp:// client and a tls:// one with another certificate (as root, also as the user nobody), and
# answers no HTTP (tests/python/study_security_test.py).
add_test(NAME robustness_cluster_security
  COMMAND ${PCDGEN_STUDY_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/study_security_test.py)
set_tests_properties(robustness_cluster_security PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 120)

# The study on hostile input: bad values refused in one line before anything is compiled or run,
# SIGTERM/SIGHUP leave nothing in TMPDIR and no process, and the files under --out follow the
# command line's output contract (a symbolic link followed, a FIFO in place, a hard link refused).
add_test(NAME robustness_hostile
  COMMAND ${PCDGEN_STUDY_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/study_hostile_test.py)
set_tests_properties(robustness_hostile PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCDGEN_PYTHON=${PCDGEN_STUDY_PYTHON}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300)

# docs/spec.schema.json (the spec format for editors): every spec of systems/, examples/ and tests/
# that it refuses is refused by pcdgen too, it refuses the structural faults of tests/bad_input,
# and it lists the same keys as docs/spec-format.md. Needs python3-jsonschema and PyYAML.
pcdgen_test_python(PCDGEN_SCHEMA_PYTHON "import jsonschema, yaml" python3 /usr/bin/python3)

add_test(NAME spec_schema
  COMMAND ${PCDGEN_SCHEMA_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/spec_schema_test.py)
set_tests_properties(spec_schema PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 120)

# The package installed like one (pyproject.toml): pip installs the tree into a fresh venv offline,
# and there, from another directory and without PYTHONPATH, pcdgen finds its binary ($PCDGEN, the
# install prefix, PATH), its runtime headers and templates (package data), refuses unsafe ones, and
# analyses the vertical coin. Needs Debian's venv and pip (python3-venv): the interpreter that has them.
pcdgen_test_python(PCDGEN_PACKAGE_PYTHON "import venv, setuptools, wheel" /usr/bin/python3 python3)

add_test(NAME python_package_install
  COMMAND ${PCDGEN_PACKAGE_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/package_install_test.py)
set_tests_properties(python_package_install PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300)

# The run viewer (`pcdgen simulate --html`, docs/cli.md) in a headless Chromium over DevTools
# (tests/python/viewer_test.py): no console message, the decimation's frame count, the robot at its
# logged poses in screenshots, a hostile description shown as text. Skips (77) without chromium or
# python3-websocket, which scripts/install-deps.sh installs.
pcdgen_test_python(PCDGEN_VIEWER_PYTHON "import websocket" python3 /usr/bin/python3)

add_test(NAME run_viewer_browser
  COMMAND ${PCDGEN_VIEWER_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.py)
set_tests_properties(run_viewer_browser PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_VIEWER_PAGE=$<TARGET_FILE:run_viewer_page>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCDGEN_TEST_PREBUILT=${PCDGEN_TEST_PREBUILT}"
  SKIP_RETURN_CODE 77
  FIXTURES_REQUIRED coin_simulator
  TIMEOUT 120)

# The example notebook executed by nbconvert on Debian's kernel (examples/notebook): every cell,
# both figures, and its PBVC time against the command line's. Skips (77) without nbconvert.
pcdgen_test_python(PCDGEN_NOTEBOOK_PYTHON "import numpy, pybind11, nbconvert, ipykernel; from dask import distributed"
                   python3 /usr/bin/python3)
add_test(NAME example_notebook
  COMMAND ${PCDGEN_NOTEBOOK_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/notebook_test.py)
set_tests_properties(example_notebook PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 600)

# The study's settings stated once (_study_settings.py): rerun lines parse back to the same
# settings, every setting in the parser and in docs/robustness.md, bad values refused alike.
add_test(NAME robustness_settings
  COMMAND ${PCDGEN_STUDY_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/study_settings_test.py)
set_tests_properties(robustness_settings PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 120)

# simulate(traction_limit=...) (the traction-limited command) on the coin: compiles its module.
add_test(NAME python_traction_limit
  COMMAND ${PCDGEN_TEST_PYTHON} ${PCDGEN_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/traction_limit_module_test.py)
set_tests_properties(python_traction_limit PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/generator/python;PCDGEN=$<TARGET_FILE:pcdgen>;PCDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300)
