# Fuzzing and the mutation corpus (docs/testing.md).
#
# The fuzz targets' contract (read a spec, build its model; only located SpecError/SpecErrors may
# escape) is in fuzz_contract.cpp. With -DPCDGEN_FUZZ=ON (clang) they are libFuzzer programs,
# run by run_fuzzer.sh; in every build the same targets are linked with replay_main.cpp and
# replay their seeds under ctest, so the harness itself is tested everywhere.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_library(pcdgen_fuzz_contract STATIC fuzz_contract.cpp)
target_link_libraries(pcdgen_fuzz_contract PUBLIC pcdgen_core)

foreach(target spec expression)
  add_executable(pcdgen_${target}_replay ${target}_fuzzer.cpp replay_main.cpp)
  target_link_libraries(pcdgen_${target}_replay PRIVATE pcdgen_fuzz_contract)
  if(PCDGEN_FUZZ)
    add_executable(pcdgen_${target}_fuzzer ${target}_fuzzer.cpp)
    target_link_libraries(pcdgen_${target}_fuzzer PRIVATE pcdgen_fuzz_contract)
    target_link_options(pcdgen_${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

set(seed_dirs ${PROJECT_SOURCE_DIR}/systems ${PROJECT_SOURCE_DIR}/tests/bad_input/specs
    ${PROJECT_SOURCE_DIR}/tests/analysis/specs/claims ${PROJECT_SOURCE_DIR}/tests/analysis/specs/new_systems)
add_test(NAME fuzz_spec_seeds COMMAND pcdgen_spec_replay ${seed_dirs})
add_test(NAME fuzz_expression_seeds COMMAND pcdgen_expression_replay ${CMAKE_CURRENT_SOURCE_DIR}/expression_seeds)

# Each spec is allowed 10 s in an optimised build. Sanitized code runs 2-5 times slower and
# ASan reserves terabytes of address space, so there the limit is 40 s and no RLIMIT_AS is set.
if(PCDGEN_SANITIZE)
  set(spec_limits --timeout 40 --memory-mb 0)
else()
  set(spec_limits --timeout 10 --memory-mb 4096)
endif()

# The mutation corpus: 550 deterministic mutants of systems/*.yaml (mutants.py), in 8 shards so
# that ctest -j spreads them over the cores.
set(shards 8)
math(EXPR last "${shards} - 1")
foreach(shard RANGE ${last})
  add_test(NAME fuzz_mutants_${shard}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_specs.py --pcdgen $<TARGET_FILE:pcdgen>
            ${spec_limits} --shard ${shard}/${shards} --mutants ${PROJECT_SOURCE_DIR}/systems)
  set_tests_properties(fuzz_mutants_${shard} PROPERTIES TIMEOUT 1800)
endforeach()

# Every finding of the fuzzers and the mutants, kept as a spec under the same contract.
add_test(NAME fuzz_findings
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_specs.py --pcdgen $<TARGET_FILE:pcdgen>
          ${spec_limits} --specs ${CMAKE_CURRENT_SOURCE_DIR}/findings)
set_tests_properties(fuzz_findings PROPERTIES TIMEOUT 1800)
