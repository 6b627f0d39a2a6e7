# A project outside formsim: it finds the installed package and runs a scene.
cmake_minimum_required(VERSION 3.20)
project(formsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(formsim 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE formsim::engine)
