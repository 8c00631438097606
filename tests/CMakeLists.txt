# Unit and system tests, all under ctest. PCDGEN_BINARY and PCDGEN_SOURCE_DIR let tests run the
# real command line on the real spec files.
include(GoogleTest)

function(pcdgen_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcdgen_core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PCDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PCDGEN_BINARY="$<TARGET_FILE:pcdgen>")
  add_dependencies(${name} pcdgen)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

pcdgen_test(symbolic_test symbolic/simplify_test.cpp symbolic/expression_parser_test.cpp symbolic/compiled_expression_test.cpp
                          symbolic/linear_algebra_test.cpp symbolic/canonical_order_test.cpp)
pcdgen_test(paper_systems_test analysis/paper_systems_test.cpp analysis/controllability_test.cpp analysis/claims_test.cpp
                                analysis/switching_thresholds_test.cpp)
pcdgen_test(new_systems_test analysis/new_systems_test.cpp analysis/zero_set_test.cpp)
pcdgen_test(design_test design/design_test.cpp)
pcdgen_test(determinism_test symbolic/determinism_test.cpp)
pcdgen_test(plot_test cli/plot_test.cpp analysis/actuators_model_test.cpp)

add_subdirectory(bad_input)
add_subdirectory(generated_code)

# make install + a user project built from the installed package (examples/my_robot).
add_test(NAME install_and_build_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_build_example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_build_example PROPERTIES TIMEOUT 600)

# pcdgen simulate / generate end to end (compiles one simulator into a private cache).
add_test(NAME simulate_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(simulate_cli PROPERTIES TIMEOUT 600)

# pcdgen design end to end: report, JSON, fragment round trip, quiet Ipopt, refusals.
add_test(NAME design_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/design_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(design_cli PROPERTIES TIMEOUT 300)

# Determinism across processes: ASLR on (three runs) and off (setarch -R), byte-compared.
add_test(NAME determinism_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/determinism_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(determinism_cli PROPERTIES TIMEOUT 900)
