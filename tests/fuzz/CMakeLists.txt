# libFuzzer targets for the scenario loader (clang only; off by default).
# From the project (tests/CMakeLists.txt: if(CDDR_FUZZ) add_subdirectory(fuzz) endif()):
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCDDR_FUZZ=ON
# then
#   cmake --build build-fuzz --target fuzz_scenario fuzz_overrides
#   build-fuzz/fuzz_scenario -max_total_time=120 -max_len=4096 tests/fuzz/corpus/fuzz_scenario
# The loader builds the model it reads (the robot, the trajectory and the
# controller), so the targets link the loader with the plugin library.
# The corpora in corpus/<target>/ are also replayed by test_scenario
# (ScenarioCorpus.*) in every normal build.
option(CDDR_FUZZ "Build the libFuzzer targets (needs clang and libclang-rt-14-dev)" OFF)
if(CDDR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CDDR_FUZZ needs clang (CXX=clang++)")
  endif()
  # The loader and what it builds, instrumented for coverage, address and UB checks.
  foreach(lib cddr_scenario cddr_runfiles cddr_plugin cddr_geometry)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  endforeach()
  foreach(t fuzz_scenario fuzz_overrides)
    add_executable(${t} ${t}.cpp)
    target_link_libraries(${t} PRIVATE cddr_scenario)
    target_compile_options(${t} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
