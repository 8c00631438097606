# Unit and system tests, all under ctest. PCDGEN_BINARY and PCDGEN_SOURCE_DIR let tests run the
# real command line on the real spec files.
include(GoogleTest)

function(pcdgen_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcdgen_core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/
  target_compile_definitions(${name} PRIVATE
    PCDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PCDGEN_BINARY="$<TARGET_FILE:pcdgen>")
  add_dependencies(${name} pcdgen)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# The folders mirror generator/'s stages (spec, symbolic, model, analysis, design, emit, report,
# sim, io); cli/ runs the real command line, generated_code/ compiles and runs what pcdgen emits.
pcdgen_test(spec_test spec/spec_reader_test.cpp)
pcdgen_test(symbolic_test symbolic/simplify_test.cpp symbolic/expression_parser_test.cpp
                          symbolic/linear_algebra_test.cpp symbolic/canonical_order_test.cpp
                          symbolic/trig_canonical_test.cpp symbolic/interval_test.cpp)
# The whole pipeline twice in one process: the canonical order (symbolic/) makes every output
# independent of GiNaC's symbol serial numbers.
pcdgen_test(determinism_test symbolic/determinism_test.cpp)
pcdgen_test(model_test model/actuators_model_test.cpp model/angles_model_test.cpp model/rotor_inertia_model_test.cpp)
pcdgen_test(paper_systems_test analysis/paper_systems_test.cpp analysis/controllability_test.cpp analysis/claims_test.cpp
                                analysis/switching_thresholds_test.cpp analysis/controller_plan_test.cpp
                                analysis/compiled_expression_test.cpp
                                analysis/gramian_test.cpp analysis/sample_period_test.cpp)
pcdgen_test(new_systems_test analysis/new_systems_test.cpp analysis/zero_set_test.cpp analysis/uncertainty_test.cpp
                             analysis/trig_identities_test.cpp analysis/transcendental_roots_test.cpp
                             analysis/definiteness_test.cpp)
pcdgen_test(design_test design/design_test.cpp design/sparse_structures_test.cpp)
# Golden files (tests/support/golden.hpp): `make update-golden` rewrites them after an intended
# change of the output (docs/testing.md). The emit test runs generate's front half, cli/pipeline.cpp.
pcdgen_test(emit_test emit/emitted_files_golden_test.cpp emit/agent_loop_test.cpp emit/edge_loop_test.cpp
                    emit/system_bodies_test.cpp
                    ${PROJECT_SOURCE_DIR}/generator/cli/pipeline.cpp)
# The report test renders analyze's reports through the command's own cli/analysis_reports.cpp.
pcdgen_test(report_test report/report_golden_test.cpp report/report_format_keys_test.cpp report/markdown_text_test.cpp
                      ${PROJECT_SOURCE_DIR}/generator/cli/analysis_reports.cpp)
add_custom_target(update_golden
  COMMAND ${CMAKE_COMMAND} -E env PCDGEN_UPDATE_GOLDEN=1 $<TARGET_FILE:emit_test> --gtest_filter=*Golden*
  COMMAND ${CMAKE_COMMAND} -E env PCDGEN_UPDATE_GOLDEN=1 $<TARGET_FILE:report_test> --gtest_filter=*Golden*
  DEPENDS emit_test report_test
  COMMENT "pcdgen: rewriting tests/emit/golden and tests/report/golden (review the diff)")
# Obstacles: critical points against closed forms, the barrier of polygons, the clearance columns.
pcdgen_test(obstacles_test obstacles/navigation_test.cpp obstacles/barrier_factor_test.cpp obstacles/gap_flow_test.cpp)
pcdgen_test(plot_test sim/plot_test.cpp sim/decimation_test.cpp sim/progress_test.cpp sim/run_viewer_test.cpp
            sim/csv_schema_test.cpp)
# The viewer's page from a CSV and given texts, for tests/python/viewer_test.py's hostile description.
add_executable(run_viewer_page sim/run_viewer_page.cpp)
target_link_libraries(run_viewer_page PRIVATE pcdgen_core)
pcdgen_test(content_hash_test io/content_hash_test.cpp)
pcdgen_test(subprocess_test io/subprocess_test.cpp)
pcdgen_test(temporary_files_test io/temporary_files_test.cpp)

# The stage order of generator/ (scripts/check_stage_includes.sh, run by the build): includes
# against the flow, GiNaC in spec/, Ipopt outside design/ are rejected with file:line.
add_test(NAME stage_includes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build/stage_includes_test.sh ${PROJECT_SOURCE_DIR})

add_subdirectory(bad_input)
add_subdirectory(generated_code)
add_subdirectory(mujoco)
pcdgen_test(plant_block_test mujoco/plant_block_test.cpp)
add_subdirectory(fuzz)

# make install + a user project built from the installed package (examples/my_robot).
add_test(NAME install_and_build_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_build_example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_build_example PROPERTIES TIMEOUT 600)
# pcdgen add_subdirectory()ed by a parent project: the parent's flags, standard and tests stay its
# own; pcdgen::pcdgen, pcdgen::controller (with its interface definition) are usable (configure only).
add_test(NAME cmake_subproject
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/subproject_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake_subproject PROPERTIES TIMEOUT 300)

# examples/robot_loop from the installed package: plant and controller processes over UNIX
# datagram sockets on the emulated 3-robot experiment (converges; hostile datagrams dropped;
# reproduces pcdgen simulate).
add_test(NAME robot_loop_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/robot_loop_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(robot_loop_example PROPERTIES TIMEOUT 600)

# pcdgen simulate / generate end to end (compiles one simulator into a private cache).
add_test(NAME simulate_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(simulate_cli PROPERTIES TIMEOUT 600)

# The obstacle scenarios end to end: the report's claim and saddles, clearance on every sample.
add_test(NAME obstacles_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/obstacles_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(obstacles_cli PROPERTIES TIMEOUT 600)
add_test(NAME obstacles_saturation_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/obstacles_saturation_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(obstacles_saturation_cli PROPERTIES TIMEOUT 600)

# pcdgen design end to end: report, JSON, fragment round trip, quiet Ipopt, refusals.
add_test(NAME design_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/design_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(design_cli PROPERTIES TIMEOUT 300)

# pcdgen tune end to end on the coin (docs/tuning.md): improvement on fresh runs, every feasible
# candidate's constraints recomputed from the log, 1 and 2 workers byte-identical, refusals.
add_test(NAME tune_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tune/tune_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(tune_cli PROPERTIES TIMEOUT 600)
# pcdgen tune --controller pbvc,pbsc (joint) and --switching-candidates on the coin (docs/tuning.md).
add_test(NAME tune_joint
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tune/tune_joint_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(tune_joint PROPERTIES TIMEOUT 900)
# pcdgen tune --dask: a LocalCluster of 1 and of 2 workers byte-identical with the local search;
# scheduler addresses refused.
add_test(NAME tune_dask
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tune/tune_dask_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(tune_dask PROPERTIES TIMEOUT 600)

# Simulator cache and process handling. The fixture compiles the coin's
# simulator once; the tests then build cache entries by copying it (tests/cli/copying_cxx.sh).
set(PCDGEN_TEST_PREBUILT ${PROJECT_BINARY_DIR}/test-simulators)
add_test(NAME simulator_prebuilt
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulator_prebuilt.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR}
          ${PCDGEN_TEST_PREBUILT})
set_tests_properties(simulator_prebuilt PROPERTIES FIXTURES_SETUP coin_simulator TIMEOUT 600)
add_test(NAME simulator_cache
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulator_cache_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR}
          ${PCDGEN_TEST_PREBUILT})
set_tests_properties(simulator_cache PROPERTIES FIXTURES_REQUIRED coin_simulator TIMEOUT 300)
# Hostile numbers (NaN, ±inf, out of range, overflowing run lengths) to every number option, Monte
# Carlo runs with their options, and report text that would forge structure.
add_test(NAME hostile_numbers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_numbers_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR}
          ${PCDGEN_TEST_PREBUILT})
set_tests_properties(hostile_numbers PROPERTIES FIXTURES_REQUIRED coin_simulator TIMEOUT 300)
# `pcdgen robustness` from a directory with planted Python modules: none runs.
add_test(NAME robustness_shadowing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/robustness_shadowing_test.sh $<TARGET_FILE:pcdgen>)
set_tests_properties(robustness_shadowing PROPERTIES TIMEOUT 120)
add_test(NAME simulate_hostile_paths
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_hostile_paths_test.sh $<TARGET_FILE:pcdgen>
          ${PROJECT_SOURCE_DIR} ${PCDGEN_TEST_PREBUILT})
set_tests_properties(simulate_hostile_paths PROPERTIES FIXTURES_REQUIRED coin_simulator TIMEOUT 300)

# The Python module: analyse, generate, compile, simulate against the CLI (tests/python).
add_subdirectory(python)

# Output targets: devices, FIFOs, symbolic and hard links, directories, the same file twice, empty
# names, unwritable places, all-or-nothing pairs, no temporaries left (docs/cli.md, "Output files").
add_test(NAME output_targets
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_targets_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(output_targets PROPERTIES TIMEOUT 300)
# The conventions shared by every command: missing output folders made when the files are written,
# `-` as standard output for every file option, `-` refused for a directory option.
add_test(NAME output_conventions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_conventions_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(output_conventions PROPERTIES TIMEOUT 300)
# realism's parameter spread and the spec's `spread: false` (compiles two coin simulators).
add_test(NAME param_spread
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/param_spread_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(param_spread PROPERTIES TIMEOUT 600)
# pcdgen import-urdf: systems/urdf/wmr.urdf imports to wmr.yaml's M, Ds, β; hostile URDFs refused.
add_test(NAME urdf_import
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/urdf/urdf_import_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(urdf_import PROPERTIES TIMEOUT 300)

# Simulation faults end to end (compiles one simulator into a private cache).
add_test(NAME simulation_faults_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulation_faults_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(simulation_faults_cli PROPERTIES TIMEOUT 600)

# Determinism across processes: ASLR on (three runs) and off (setarch -R), byte-compared.
add_test(NAME determinism_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/determinism_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(determinism_cli PROPERTIES TIMEOUT 900)
