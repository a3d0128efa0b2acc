find_package(benchmark REQUIRED)   # libbenchmark-dev
add_executable(cddr_bench bench_main.cpp)
target_link_libraries(cddr_bench PRIVATE cddr_runner benchmark::benchmark)
set_target_properties(cddr_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
