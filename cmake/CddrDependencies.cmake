# Every dependency comes from a Debian 12 package (see README "Setup").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # libeigen3-dev
find_package(yaml-cpp REQUIRED)                       # libyaml-cpp-dev
find_package(nlohmann_json 3 REQUIRED)                # nlohmann-json3-dev
find_package(CLI11 REQUIRED)                          # libcli11-dev
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # coinor-libipopt-dev
add_library(cddr::ipopt ALIAS PkgConfig::IPOPT)

# Simbody: Debian's libsimbody-dev, or with -DCDDR_SIMBODY_PREFIX=DIR the one
# tools/fast_simbody.sh built there in Release (issue 15).
set(CDDR_SIMBODY_PREFIX "" CACHE PATH
    "Use the Simbody installed in this prefix (tools/fast_simbody.sh) instead of Debian's")
if(CDDR_SIMBODY_PREFIX)
  find_package(Simbody 3.7 CONFIG PATHS "${CDDR_SIMBODY_PREFIX}" NO_DEFAULT_PATH)
  if(NOT Simbody_FOUND)
    message(FATAL_ERROR "cddr: no Simbody 3.7 package under CDDR_SIMBODY_PREFIX=${CDDR_SIMBODY_PREFIX} "
            "(looked for SimbodyConfig.cmake there); build one with tools/fast_simbody.sh --prefix "
            "${CDDR_SIMBODY_PREFIX}, or leave CDDR_SIMBODY_PREFIX empty for Debian's")
  endif()
else()
  find_package(Simbody 3.7 REQUIRED CONFIG)
endif()
add_library(cddr_simbody INTERFACE)
target_link_libraries(cddr_simbody INTERFACE ${Simbody_LIBRARIES})
target_include_directories(cddr_simbody INTERFACE ${Simbody_INCLUDE_DIR})
add_library(cddr::simbody ALIAS cddr_simbody)

# NDEBUG must be the library's: StateImpl.h has data members that exist only
# without NDEBUG, so a translation unit that includes a Simbody header with
# the other setting disagrees with the library on the layout of StateImpl and
# crashes in realizeTopology(), even in Release. Debian builds Simbody without
# NDEBUG; tools/fast_simbody.sh with it. Detected from the library, not
# assumed: only a Simbody built without NDEBUG defines
# CacheEntryInfo::validatePrerequisiteVersions (StateImpl.h declares it under
# #ifndef NDEBUG beside those members), so a probe that takes its address
# links only against such a library.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES ${Simbody_INCLUDE_DIR})
set(CMAKE_REQUIRED_LIBRARIES ${Simbody_LIBRARIES})
set(CMAKE_REQUIRED_QUIET ON)
set(_cddr_probe_link [=[
#include <SimTKcommon.h>
int main() { SimTK::State s; return s.getNumSubsystems(); }
]=])
set(_cddr_probe_debug [=[
#include <SimTKcommon.h>
int main() {
  void (SimTK::CacheEntryInfo::*f)(const SimTK::StateImpl&) const =
      &SimTK::CacheEntryInfo::validatePrerequisiteVersions;
  return f == nullptr;
}
]=])
# Re-probed at every configure: the answer belongs to the library found now.
unset(CDDR_SIMBODY_LINKS CACHE)
unset(CDDR_SIMBODY_DEBUG_LAYOUT CACHE)
set(CMAKE_REQUIRED_FLAGS "-UNDEBUG")
check_cxx_source_compiles("${_cddr_probe_link}" CDDR_SIMBODY_LINKS)
if(NOT CDDR_SIMBODY_LINKS)
  message(FATAL_ERROR "cddr: cannot build and link a program against the Simbody found in "
          "${Simbody_DIR} (libraries ${Simbody_LIBRARIES}); see CMakeFiles/CMakeError.log")
endif()
check_cxx_source_compiles("${_cddr_probe_debug}" CDDR_SIMBODY_DEBUG_LAYOUT)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_INCLUDES)
unset(CMAKE_REQUIRED_LIBRARIES)
if(CDDR_SIMBODY_DEBUG_LAYOUT)
  set(CDDR_SIMBODY_NDEBUG_FLAG "-UNDEBUG")
  set(_cddr_simbody_kind "built without NDEBUG (its debug checks on): Simbody code compiled with -UNDEBUG")
else()
  set(CDDR_SIMBODY_NDEBUG_FLAG "-DNDEBUG")
  set(_cddr_simbody_kind "built with NDEBUG (Release): Simbody code compiled with -DNDEBUG")
endif()
if(CDDR_SIMBODY_PREFIX AND CDDR_SIMBODY_DEBUG_LAYOUT)
  message(FATAL_ERROR "cddr: CDDR_SIMBODY_PREFIX=${CDDR_SIMBODY_PREFIX} holds a Simbody built "
          "without NDEBUG (it defines CacheEntryInfo::validatePrerequisiteVersions), which is no faster "
          "than Debian's; build a Release one there with tools/fast_simbody.sh --prefix "
          "${CDDR_SIMBODY_PREFIX}, or leave CDDR_SIMBODY_PREFIX empty for Debian's")
endif()
message(STATUS "cddr: Simbody ${Simbody_VERSION} from ${Simbody_DIR}, ${_cddr_simbody_kind}")

# Mark source files that include Simbody headers.
function(cddr_simbody_sources)
  set_source_files_properties(${ARGN}
    PROPERTIES COMPILE_OPTIONS "${CDDR_SIMBODY_NDEBUG_FLAG}")
endfunction()

# The programs' allocator (issue 15). Simbody makes and frees small matrices
# and vectors in every evaluation (calcGMInvGt, FactorQTZ, the projections):
# glibc's malloc and free were 15 % of the instructions of a 1 kHz paper run
# (callgrind, Release Simbody). The cddr program and the benchmarks link
# tcmalloc (libgoogle-perftools-dev), which replaces malloc for the whole
# process; the plugin library does not, as a library must not choose its
# user's allocator. Off in sanitizer builds, whose runtime brings its own.
option(CDDR_TCMALLOC "Link the cddr program and cddr_bench against tcmalloc (libgoogle-perftools-dev)" ON)
add_library(cddr_program_allocator INTERFACE)
if(CDDR_TCMALLOC AND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${CMAKE_BUILD_TYPE}} ${CMAKE_EXE_LINKER_FLAGS}" MATCHES "-fsanitize")
  message(STATUS "cddr: sanitizer build: the programs keep glibc's malloc (CDDR_TCMALLOC ignored)")
elseif(CDDR_TCMALLOC)
  pkg_check_modules(TCMALLOC IMPORTED_TARGET libtcmalloc_minimal)
  if(NOT TCMALLOC_FOUND)
    message(FATAL_ERROR "cddr: tcmalloc not found (pkg-config libtcmalloc_minimal): install Debian's "
            "libgoogle-perftools-dev (./setup.sh does), or configure with -DCDDR_TCMALLOC=OFF to keep glibc's malloc")
  endif()
  target_link_libraries(cddr_program_allocator INTERFACE PkgConfig::TCMALLOC)
  message(STATUS "cddr: the programs link tcmalloc ${TCMALLOC_VERSION}")
endif()
