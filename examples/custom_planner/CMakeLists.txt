# A program with a planner of its own. The test suite builds it in formsim's
# tree; on its own it builds against an installed formsim:
#   cmake -S examples/custom_planner -B build -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.20)
project(custom_planner LANGUAGES CXX)
if(NOT TARGET formsim::engine)
  set(CMAKE_CXX_STANDARD 20)
  find_package(formsim 0.1 REQUIRED)
endif()
# The planner's file is one of the program's own sources, so its registrar
# is always linked.
add_executable(custom_planner main.cpp beeline_planner.cpp)
target_link_libraries(custom_planner PRIVATE formsim::engine)
