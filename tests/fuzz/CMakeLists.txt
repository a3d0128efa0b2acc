# libFuzzer targets for the scenario loader (clang only; off by default).
# Either from the project (tests/CMakeLists.txt: if(CDDR_FUZZ) add_subdirectory(fuzz) endif()):
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCDDR_FUZZ=ON
# or on its own (needs only yaml-cpp and Eigen's headers, not Simbody):
#   CC=clang CXX=clang++ cmake -S tests/fuzz -B build-fuzz -DCDDR_FUZZ=ON
# then
#   cmake --build build-fuzz --target fuzz_scenario fuzz_overrides
#   build-fuzz/fuzz_scenario -max_total_time=120 -max_len=4096 tests/fuzz/corpus/fuzz_scenario
# The corpora in corpus/<target>/ are also replayed by test_scenario
# (ScenarioCorpus.*) in every normal build.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(cddr_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(yaml-cpp REQUIRED)
  find_package(Eigen3 REQUIRED NO_MODULE)
  set(CDDR_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
else()
  set(CDDR_ROOT ${PROJECT_SOURCE_DIR})
endif()
option(CDDR_FUZZ "Build the libFuzzer targets (needs clang and libclang-rt-14-dev)" OFF)
if(CDDR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CDDR_FUZZ needs clang (CXX=clang++)")
  endif()
  # The loader itself, instrumented for coverage, address and UB checks.
  add_library(cddr_scenario_fuzz STATIC ${CDDR_ROOT}/scenarios/loader/scenario.cpp
    ${CDDR_ROOT}/scenarios/loader/scenario_schema.cpp ${CDDR_ROOT}/scenarios/loader/scenario_text.cpp
    ${CDDR_ROOT}/plugin/src/geometry.cpp)
  target_include_directories(cddr_scenario_fuzz PUBLIC ${CDDR_ROOT}/scenarios/loader ${CDDR_ROOT}/plugin/include)
  target_link_libraries(cddr_scenario_fuzz PUBLIC yaml-cpp Eigen3::Eigen)
  target_compile_options(cddr_scenario_fuzz PUBLIC -g -O1 -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined)
  foreach(t fuzz_scenario fuzz_overrides)
    add_executable(${t} ${t}.cpp)
    target_link_libraries(${t} PRIVATE cddr_scenario_fuzz)
    target_compile_options(${t} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
