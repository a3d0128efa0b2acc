find_package(GTest REQUIRED)   # libgtest-dev
include(GoogleTest)

# One test binary per area of the code, mirroring plugin/ and scenarios/.
function(cddr_test name)
  cmake_parse_arguments(T "SIMBODY" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  if(T_SIMBODY)
    cddr_simbody_sources(${T_SOURCES})
    target_link_libraries(${name} PRIVATE cddr::simbody)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "CDDR_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

cddr_test(test_allocator SOURCES test_allocator_point_mass.cpp test_allocator_seeding.cpp
  test_allocator_platform.cpp LIBS cddr::plugin)
cddr_test(test_robot      SOURCES test_robot.cpp test_robot_tangent_exit.cpp LIBS cddr::plugin)
cddr_test(test_platform   SOURCES test_platform.cpp   LIBS cddr::plugin)
cddr_test(test_pulley_exit SOURCES test_pulley_exit.cpp LIBS cddr::plugin)
cddr_test(test_trajectory SOURCES test_trajectory.cpp LIBS cddr::plugin)
cddr_test(test_paths      SOURCES test_paths_profiles.cpp test_paths_shapes.cpp LIBS cddr::plugin)
cddr_test(test_reduced    SOURCES test_reduced.cpp    LIBS cddr::plugin)
cddr_test(test_controller SOURCES test_controller_allocation.cpp test_controller_sensing.cpp LIBS cddr::plugin)
cddr_test(test_workspace  SOURCES test_workspace.cpp test_workspace_torque.cpp LIBS cddr::plugin)
cddr_test(test_simbody    SOURCES test_simbody.cpp    LIBS cddr::plugin)
cddr_test(test_platform_plants SOURCES test_platform_plants.cpp LIBS cddr::plugin)
cddr_test(test_platform_dynamic SOURCES test_platform_dynamic.cpp LIBS cddr::plugin)
cddr_test(test_friction SOURCES test_friction.cpp LIBS cddr::plugin)
cddr_test(test_simbody_components SOURCES test_simbody_components.cpp test_simbody_tangent_exits.cpp LIBS cddr::plugin SIMBODY)
cddr_test(test_slack_model SOURCES test_slack_model.cpp LIBS cddr::plugin SIMBODY)
cddr_test(test_timing     SOURCES test_timing.cpp     LIBS cddr::plugin)
cddr_test(test_preflight  SOURCES test_preflight.cpp  LIBS cddr::plugin)
cddr_test(test_scenario SOURCES test_scenario_parse.cpp test_scenario_reject.cpp test_scenario_robustness.cpp
  test_scenario_docs.cpp LIBS cddr_scenario)
cddr_test(test_path_files SOURCES test_path_files.cpp LIBS cddr_scenario cddr::plugin GTest::gmock)
cddr_test(test_runner     SOURCES test_runner_outputs.cpp test_runner_failures.cpp test_runner_figures.cpp
  LIBS cddr_cli cddr_runner cddr_render nlohmann_json::nlohmann_json GTest::gmock)
# The CLI tests run the program itself.
target_compile_definitions(test_runner PRIVATE CDDR_BINARY="$<TARGET_FILE:cddr>"
  CDDR_RENDER_MODULE_FILE="$<TARGET_FILE_NAME:cddr_render_module>")
add_dependencies(test_runner cddr)
cddr_test(test_paper      SOURCES test_paper.cpp      LIBS cddr_runner)
# Inputs and situations at the edges, run against the program.
cddr_test(test_edges      SOURCES test_edges.cpp      LIBS cddr_cli cddr_runner nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(test_edges PRIVATE CDDR_BINARY="$<TARGET_FILE:cddr>")
add_dependencies(test_edges cddr)

# Rendering, video, plots and reports (render/).
add_subdirectory(render)
cddr_test(test_cable_models SOURCES test_cable_models.cpp LIBS cddr_runner)
cddr_test(test_workspace_map SOURCES test_workspace_map.cpp LIBS cddr_runner cddr_render)

# The Slurm backend of `cddr sweep` against a real one-node Slurm cluster.
add_subdirectory(slurm)

# libFuzzer targets for the scenario loader and --set (clang; off by default):
#   CC=clang CXX=clang++ cmake -S tests/fuzz -B build-fuzz -DCDDR_FUZZ=ON
if(CDDR_FUZZ)
  add_subdirectory(fuzz)
endif()

# Every shipped scenario, run end to end by the program with rendering.
cddr_test(test_shipped SOURCES test_shipped.cpp LIBS cddr_scenario cddr_render)
target_compile_definitions(test_shipped PRIVATE CDDR_BINARY="$<TARGET_FILE:cddr>"
  CDDR_SOURCE_DIR_AT_BUILD="${CMAKE_SOURCE_DIR}")
add_dependencies(test_shipped cddr cddr_render_module)

# The rigid-cable stress sweeps of scenarios/sweeps/ at CI size, on both
# rigid-cable methods, and every shipped scenario on the time stepper.
cddr_test(test_stress_sweep SOURCES test_stress_sweep.cpp)
target_compile_definitions(test_stress_sweep PRIVATE CDDR_BINARY="$<TARGET_FILE:cddr>"
  CDDR_SOURCE_DIR_AT_BUILD="${CMAKE_SOURCE_DIR}")
add_dependencies(test_stress_sweep cddr)

# The installed package, used by a project outside the tree.
add_test(NAME Install.ADownstreamProjectBuildsAgainstThePackage
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/install_check "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
# It builds a project of its own (~50 s): started early (COST), not last.
set_tests_properties(Install.ADownstreamProjectBuildsAgainstThePackage PROPERTIES TIMEOUT 600 COST 500)

# The Simbody NDEBUG check (cmake/CddrDependencies.cmake) at configure time:
# CDDR_SIMBODY_PREFIX pointed at Debian's Simbody (built without NDEBUG) is
# refused with the reason, before anything is compiled against it.
add_test(NAME Build.ASimbodyPrefixWithoutNDEBUGIsRefusedAtConfigure
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/simbody_prefix_check
          -DCDDR_SIMBODY_PREFIX=/usr)
set_tests_properties(Build.ASimbodyPrefixWithoutNDEBUGIsRefusedAtConfigure PROPERTIES
  PASS_REGULAR_EXPRESSION "CDDR_SIMBODY_PREFIX=/usr holds a Simbody built without NDEBUG" TIMEOUT 300)

# Every public header of the plugin compiles on its own (one translation unit
# each, the header included twice for its guard), with only the plugin's
# public include path, Eigen and Simbody: built with the rest, so a header that needs
# another one it does not include breaks the build.
file(GLOB_RECURSE CDDR_PUBLIC_HEADERS RELATIVE ${CMAKE_SOURCE_DIR}/plugin/include
     ${CMAKE_SOURCE_DIR}/plugin/include/cddr/*.hpp)
set(CDDR_HEADER_UNITS)
foreach(header ${CDDR_PUBLIC_HEADERS})
  string(MAKE_C_IDENTIFIER ${header} unit)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/public_headers/${unit}.cpp)
  file(CONFIGURE OUTPUT ${file} CONTENT "#include <${header}>\n#include <${header}>\n")
  list(APPEND CDDR_HEADER_UNITS ${file})
endforeach()
add_library(cddr_public_headers OBJECT ${CDDR_HEADER_UNITS})
target_include_directories(cddr_public_headers PRIVATE ${CMAKE_SOURCE_DIR}/plugin/include)
# Simbody for the components under cddr/simbody/, compiled as a consumer is
# (with the library's NDEBUG setting, which cddr::plugin's interface also asks for).
target_link_libraries(cddr_public_headers PRIVATE Eigen3::Eigen cddr::simbody)
target_compile_options(cddr_public_headers PRIVATE ${CDDR_SIMBODY_NDEBUG_FLAG})
target_compile_options(cddr_public_headers PRIVATE -Wall -Wextra)

# `cddr sweep`: the sweep file, and the local backend through the program.
cddr_test(test_sweep_file SOURCES test_sweep_file.cpp LIBS cddr_scenario GTest::gmock)
cddr_test(test_sweep SOURCES test_sweep.cpp LIBS cddr_scenario GTest::gmock)
target_compile_definitions(test_sweep PRIVATE CDDR_BINARY="$<TARGET_FILE:cddr>")
add_dependencies(test_sweep cddr cddr_render_module)

# Each thing defined in one place (tools/check_definitions.py): scenario keys
# spelled only in scenarios/outputs/scenario_keys.hpp, no name comparisons of
# trajectory types, no long file without a reason; and the premise that the
# script finds each of those when they are planted.
add_test(NAME Definitions.CheckScript
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_definitions.py ${CMAKE_SOURCE_DIR})
add_test(NAME Definitions.TestPremiseTheCheckFindsWhatIsPlanted
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_definitions_premise.sh ${CMAKE_SOURCE_DIR})
