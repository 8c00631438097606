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
