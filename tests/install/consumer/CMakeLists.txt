# A project outside the tree that uses the installed cddr package: the way a
# Simbody user's own project finds and links the plugin.
cmake_minimum_required(VERSION 3.20)
project(cddr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(cddr 0.1 CONFIG REQUIRED)
add_executable(paper_circle paper_circle.cpp)
target_link_libraries(paper_circle PRIVATE cddr::plugin)
