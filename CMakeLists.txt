cmake_minimum_required(VERSION 3.20)
project(cddr VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Simbody plugin for planar cable-direct-driven robots")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CDDR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CDDR_BUILD_BENCHMARKS "Build the Google Benchmark binary" ON)
option(CDDR_BUILD_EXAMPLES "Build examples/ (cddr's Simbody components in models of their own)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CddrDependencies)

# ---------------------------------------------------------------- the plugin
# Plane geometry of the anchors and of the cables' pulley exits (Eigen only),
# shared with the scenario loader and the renderer.
add_library(cddr_geometry plugin/src/geometry.cpp plugin/src/pulley_exit.cpp)
add_library(cddr::geometry ALIAS cddr_geometry)
target_include_directories(cddr_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/plugin/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(cddr_geometry PUBLIC cxx_std_17)
target_link_libraries(cddr_geometry PUBLIC Eigen3::Eigen)
target_compile_options(cddr_geometry PRIVATE -Wall -Wextra)
set_target_properties(cddr_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(cddr_plugin
  plugin/src/allocator.cpp
  plugin/src/allocator_exact.cpp
  plugin/src/allocator_exact_arrangement.cpp
  plugin/src/allocator_exact_enumeration.cpp
  plugin/src/allocator_ipopt.cpp
  plugin/src/robot.cpp
  plugin/src/robot_kinematics.cpp
  plugin/src/robot_dynamics.cpp
  plugin/src/robot_estimation.cpp
  plugin/src/trajectory.cpp
  plugin/src/trajectory_spec.cpp
  plugin/src/paths.cpp
  plugin/src/paths_figures.cpp
  plugin/src/plants.cpp
  plugin/src/controller.cpp
  plugin/src/controller_stages.cpp
  plugin/src/preflight.cpp
  plugin/src/reduced_plant.cpp
  plugin/src/run_clock.cpp
  plugin/src/simbody_plant.cpp
  plugin/src/simbody/cable_event_stepper.cpp
  plugin/src/simbody/cable_set.cpp
  plugin/src/simbody/cable_switching.cpp
  plugin/src/simbody/cable_time_stepper.cpp
  plugin/src/simbody/controller_force.cpp
  plugin/src/simbody/pulleys.cpp
  plugin/src/workspace.cpp
)
add_library(cddr::plugin ALIAS cddr_plugin)
target_include_directories(cddr_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/plugin/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(cddr_plugin PUBLIC cxx_std_17)
# Simbody is public: the components under cddr/simbody/ are Simbody handle
# classes. Code that includes Simbody's headers must have the library's NDEBUG
# setting (detected in cmake/CddrDependencies.cmake: -UNDEBUG for Debian's
# Simbody, -DNDEBUG for a Release one), so a consumer gets it from the
# plugin's interface; the plugin itself keeps NDEBUG (Eigen's asserts off in
# the controller and the allocators) and uses the library's setting only in
# the files that include Simbody.
target_link_libraries(cddr_plugin PUBLIC Eigen3::Eigen cddr_geometry cddr::simbody PRIVATE cddr::ipopt)
target_compile_options(cddr_plugin INTERFACE ${CDDR_SIMBODY_NDEBUG_FLAG})
cddr_simbody_sources(plugin/src/simbody_plant.cpp plugin/src/plants.cpp plugin/src/simbody/cable_event_stepper.cpp
  plugin/src/simbody/cable_set.cpp
  plugin/src/simbody/cable_switching.cpp plugin/src/simbody/cable_time_stepper.cpp plugin/src/simbody/controller_force.cpp
  plugin/src/simbody/pulleys.cpp)
target_compile_options(cddr_plugin PRIVATE -Wall -Wextra)

# ------------------------------------------- the run-output contract
# The files of a run folder and of a sweep folder (their columns, figures
# and the scene), written by the program and read by the renderer: one
# definition for both. Knows nothing of the library's objects.
# The paper's cases (scenarios/paper/paper.json and its four scenario files)
# are built in, so that the classifier, the report and the tests read one
# definition wherever the program runs.
set(CDDR_PAPER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper)
file(READ ${CDDR_PAPER_DIR}/paper.json CDDR_PAPER_JSON)
string(JSON CDDR_PAPER_CASES LENGTH "${CDDR_PAPER_JSON}" cases)
math(EXPR CDDR_PAPER_LAST "${CDDR_PAPER_CASES} - 1")
set(CDDR_PAPER_SCENARIOS "")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CDDR_PAPER_DIR}/paper.json)
foreach(i RANGE ${CDDR_PAPER_LAST})
  string(JSON file GET "${CDDR_PAPER_JSON}" cases ${i} scenario)
  file(READ ${CDDR_PAPER_DIR}/${file} text)
  string(APPEND CDDR_PAPER_SCENARIOS "  if (file == \"${file}\") return R\"cddr_yaml(${text})cddr_yaml\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CDDR_PAPER_DIR}/${file})
endforeach()
configure_file(scenarios/outputs/paper_texts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_texts.cpp @ONLY)

add_library(cddr_runfiles scenarios/outputs/run_files.cpp scenarios/outputs/scene_file.cpp
  scenarios/outputs/sweep_table.cpp scenarios/outputs/scenario_text.cpp scenarios/outputs/paper.cpp
  scenarios/outputs/workspace_file.cpp scenarios/outputs/capped_read.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_texts.cpp)
target_include_directories(cddr_runfiles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/outputs)
target_link_libraries(cddr_runfiles PUBLIC Eigen3::Eigen cddr_geometry yaml-cpp PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(cddr_runfiles PRIVATE -Wall -Wextra)
# Position-independent: cddr_render_module (render/) takes in a copy.
set_target_properties(cddr_runfiles PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---------------------------------------------------------- model loading
# A scenario file into the library's own objects: the schema (every key
# bound to the member it fills), the strict reader, the relation checks, the
# model built once, the resolved YAML and the scene description.
add_library(cddr_scenario
  scenarios/loader/key_tree.cpp scenarios/loader/yaml_text.cpp scenarios/loader/scenario_schema.cpp
  scenarios/loader/reader.cpp scenarios/loader/values.cpp scenarios/loader/relations.cpp scenarios/loader/build.cpp
  scenarios/loader/writer.cpp scenarios/loader/describe.cpp scenarios/loader/path_files.cpp
  scenarios/loader/sweep_file.cpp scenarios/loader/sweep_cases.cpp)
target_include_directories(cddr_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/loader)
target_link_libraries(cddr_scenario PUBLIC yaml-cpp cddr_runfiles cddr::plugin PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(cddr_scenario PRIVATE -Wall -Wextra)

# ------------------------------------------------------------ the program
add_library(cddr_runner scenarios/runner/run.cpp scenarios/runner/outputs.cpp scenarios/runner/out_folder.cpp
  scenarios/runner/workspace_map.cpp)
target_include_directories(cddr_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/runner)
target_link_libraries(cddr_runner PUBLIC cddr_scenario cddr::plugin PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(cddr_runner PRIVATE -Wall -Wextra)
# `cddr sweep`: the plan, workers and local pool.
target_sources(cddr_runner PRIVATE scenarios/runner/sweep.cpp scenarios/runner/sweep_local.cpp)
# The Slurm backend of `cddr sweep` (sbatch job arrays, task states).
target_sources(cddr_runner PRIVATE scenarios/runner/sweep_slurm.cpp)

# ------------------------------------------------ rendering, plots, reports
# render/ reads a run's outputs (timeseries.csv, scenario.yaml); it knows
# nothing of the simulation internals.
add_subdirectory(render)

# The program does not link cddr_render: it dlopens cddr_render_module when
# it renders (scenarios/runner/render_module.cpp), so a --no-render run does
# not load OSMesa (-> LLVM) and libav* (~0.15 s of start-up each time).
# The subcommands (one file each), a library so that tests run the program
# in-process; main.cpp is only its entry point.
add_library(cddr_cli scenarios/runner/cli.cpp scenarios/runner/console.cpp scenarios/runner/command_run.cpp
  scenarios/runner/command_check.cpp scenarios/runner/command_workspace.cpp scenarios/runner/command_sweep.cpp
  scenarios/runner/render_module.cpp)
target_link_libraries(cddr_cli PUBLIC cddr_runner cddr_render_api CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(cddr_cli PRIVATE CDDR_RENDER_MODULE_FILE="$<TARGET_FILE_NAME:cddr_render_module>")
target_compile_options(cddr_cli PRIVATE -Wall -Wextra)
add_dependencies(cddr_cli cddr_render_module)
add_executable(cddr scenarios/runner/main.cpp)
target_link_libraries(cddr PRIVATE cddr_cli cddr_program_allocator)
# The program is build/cddr, whatever the generator. Installed, it keeps the
# run-time path to libraries outside the system's folders: a Simbody from
# CDDR_SIMBODY_PREFIX (built with NDEBUG) must not be swapped for Debian's at
# run time, whose State has another layout (a crash, not an error).
set_target_properties(cddr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  INSTALL_RPATH_USE_LINK_PATH TRUE)

# Regenerates the key tables of scenarios/README.md from the schema.
add_executable(cddr_scenario_reference tools/scenario_reference.cpp)
target_link_libraries(cddr_scenario_reference PRIVATE cddr_scenario cddr_runfiles)
set_target_properties(cddr_scenario_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# ------------------------------------------------- the installed package
# `cmake --install build --prefix P` gives P/include/cddr, the static
# libraries cddr::plugin and cddr::geometry (static, as Simbody users link
# one executable per model: nothing to deploy beside it), the CMake package
# (find_package(cddr CONFIG), which finds Eigen, Simbody and Ipopt for the
# plugin's private links), bin/cddr with lib/cddr/cddr_render_module.so,
# and the shipped scenarios in share/cddr/scenarios.
include(CMakePackageConfigHelpers)
set_target_properties(cddr_plugin PROPERTIES EXPORT_NAME plugin)
set_target_properties(cddr_geometry PROPERTIES EXPORT_NAME geometry)
set_target_properties(cddr_simbody PROPERTIES EXPORT_NAME simbody)
install(TARGETS cddr_geometry cddr_plugin cddr_simbody EXPORT cddrTargets
  LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)
install(DIRECTORY plugin/include/cddr DESTINATION include)
install(EXPORT cddrTargets NAMESPACE cddr:: DESTINATION lib/cmake/cddr FILE cddrTargets.cmake)
configure_package_config_file(cmake/cddrConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cddrConfig.cmake
  INSTALL_DESTINATION lib/cmake/cddr)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cddrConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cddrConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cddrConfigVersion.cmake
  DESTINATION lib/cmake/cddr)
install(TARGETS cddr RUNTIME DESTINATION bin)
install(DIRECTORY scenarios/paper scenarios/beyond scenarios/paths scenarios/platform scenarios/sweeps
  DESTINATION share/cddr/scenarios)

if(CDDR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CDDR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CDDR_BUILD_BENCHMARKS)
  add_subdirectory(tests/benchmarks)
endif()
