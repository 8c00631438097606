# time_: Google Benchmark programs, built only by `make bench` (not by `make test`).
add_executable(pcdgen_bench EXCLUDE_FROM_ALL analyze_bench.cpp)
target_link_libraries(pcdgen_bench PRIVATE pcdgen_core benchmark::benchmark)

# One controller + dynamics step: generated code vs a generic run-time baseline (step_bench.cpp).
add_executable(pcdgen_step_bench EXCLUDE_FROM_ALL step_bench.cpp)
target_include_directories(pcdgen_step_bench PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(pcdgen_step_bench PRIVATE pcdgen::runtime benchmark::benchmark)
target_compile_options(pcdgen_step_bench PRIVATE -O2)
target_compile_definitions(pcdgen_step_bench PRIVATE NDEBUG)
