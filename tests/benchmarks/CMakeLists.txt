find_package(benchmark REQUIRED)   # libbenchmark-dev
# One binary, one file per area: bench_<area>.cpp, main in bench_main.cpp.
file(GLOB CDDR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(cddr_bench ${CDDR_BENCH_SOURCES})
target_link_libraries(cddr_bench PRIVATE cddr_runner cddr_render benchmark::benchmark cddr_program_allocator)
target_compile_options(cddr_bench PRIVATE -Wall -Wextra)
set_target_properties(cddr_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(cddr_bench PRIVATE CDDR_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}"
  CDDR_BINARY_DEFAULT="$<TARGET_FILE:cddr>")
add_dependencies(cddr_bench cddr)  # bench_cli.cpp runs the program
