# time_: Google Benchmark programs, built only by `make bench` (not by `make test`).
add_executable(pcdgen_bench EXCLUDE_FROM_ALL analyze_bench.cpp)
target_link_libraries(pcdgen_bench PRIVATE pcdgen_core benchmark::benchmark)

# pcdgen design: compiled expressions vs GiNaC evaluation, exact Hessian vs quasi-Newton.
add_executable(pcdgen_design_bench EXCLUDE_FROM_ALL design_bench.cpp)
target_link_libraries(pcdgen_design_bench PRIVATE pcdgen_core benchmark::benchmark)
target_compile_definitions(pcdgen_design_bench PRIVATE PCDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One controller + dynamics step: generated code vs a generic run-time baseline (step_bench.cpp).
add_executable(pcdgen_step_bench EXCLUDE_FROM_ALL step_bench.cpp)
target_include_directories(pcdgen_step_bench PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(pcdgen_step_bench PRIVATE pcdgen::runtime benchmark::benchmark)
target_compile_options(pcdgen_step_bench PRIVATE -O2)
target_compile_definitions(pcdgen_step_bench PRIVATE NDEBUG)

# Ring formations of N robots against their hand-written closed form (issue 13): the specs of
# bench/formation_spec.hpp, generated at build time.
add_executable(pcdgen_write_formation_spec EXCLUDE_FROM_ALL write_formation_spec.cpp)
set(formation_dir ${CMAKE_CURRENT_BINARY_DIR}/formations)
set(formation_headers)
foreach(N 4 16 64 256)
  set(spec ${formation_dir}/formation${N}.yaml)
  set(header ${formation_dir}/formation${N}/formation${N}.hpp)
  add_custom_command(OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${formation_dir}
    COMMAND pcdgen_write_formation_spec ${N} ${spec}
    COMMAND $<TARGET_FILE:pcdgen> generate ${spec} -o ${formation_dir} --quiet
    DEPENDS pcdgen pcdgen_write_formation_spec ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache
    COMMENT "pcdgen: generating the ring formation of ${N} robots")
  list(APPEND formation_headers ${header})
endforeach()
add_executable(pcdgen_formation_bench EXCLUDE_FROM_ALL formation_bench.cpp ${formation_headers})
target_include_directories(pcdgen_formation_bench PRIVATE ${formation_dir})
target_link_libraries(pcdgen_formation_bench PRIVATE pcdgen::runtime benchmark::benchmark)
target_compile_options(pcdgen_formation_bench PRIVATE -O2)
target_compile_definitions(pcdgen_formation_bench PRIVATE NDEBUG)

# The deployable controller's update() latency distribution (controller_latency_bench.cpp), on the
# committed systems and the ring formations above.
add_executable(pcdgen_controller_latency_bench EXCLUDE_FROM_ALL controller_latency_bench.cpp ${formation_headers})
target_include_directories(pcdgen_controller_latency_bench PRIVATE ${formation_dir} ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(pcdgen_controller_latency_bench PRIVATE pcdgen::runtime)
target_compile_options(pcdgen_controller_latency_bench PRIVATE -O2)
target_compile_definitions(pcdgen_controller_latency_bench PRIVATE NDEBUG)
