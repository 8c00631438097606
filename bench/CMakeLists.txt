# time_: Google Benchmark programs (`make bench`); never part of `make test`.
add_executable(pcdgen_bench analyze_bench.cpp)
target_link_libraries(pcdgen_bench PRIVATE pcdgen_core benchmark::benchmark)
