# Every dependency comes from a Debian 12 package (see README "Setup").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # libeigen3-dev
find_package(yaml-cpp REQUIRED)                       # libyaml-cpp-dev
find_package(nlohmann_json 3 REQUIRED)                # nlohmann-json3-dev
find_package(CLI11 REQUIRED)                          # libcli11-dev
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # coinor-libipopt-dev
add_library(cddr::ipopt ALIAS PkgConfig::IPOPT)

# libsimbody-dev. Debian builds Simbody without NDEBUG and StateImpl.h has
# debug-only data members, so every translation unit that includes a Simbody
# header must also be compiled without NDEBUG, or the object layouts disagree
# and realizeTopology() crashes, even in Release.
find_package(Simbody 3.7 REQUIRED CONFIG)
add_library(cddr_simbody INTERFACE)
target_link_libraries(cddr_simbody INTERFACE ${Simbody_LIBRARIES})
target_include_directories(cddr_simbody INTERFACE ${Simbody_INCLUDE_DIR})
add_library(cddr::simbody ALIAS cddr_simbody)

# Mark source files that include Simbody headers.
function(cddr_simbody_sources)
  set_source_files_properties(${ARGN}
    PROPERTIES COMPILE_OPTIONS "-UNDEBUG")
endfunction()
