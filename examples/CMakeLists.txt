# Examples that put cddr's Simbody components into models of their own.
# Built in-tree (add_subdirectory from the top level) or as a project of its
# own against an installed cddr:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.20)
if(NOT TARGET cddr::plugin)
  project(cddr_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  find_package(cddr 0.1 CONFIG REQUIRED)
endif()
foreach(example paper_robot payload_pendulum wall_spring)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE cddr::plugin)
endforeach()
