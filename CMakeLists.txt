cmake_minimum_required(VERSION 3.20)
project(formsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FORMSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FORMSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
# OFF builds the engine, the scene registry and the engine's tests alone:
# no OpenCV, no CLI.
option(FORMSIM_UI "Build the OpenCV UI, the CLI and their tests" ON)
option(FORMSIM_WERROR "Treat warnings as errors" OFF)
# The Python module formsim (pybind11, numpy at run time): build/python.
option(FORMSIM_PYTHON "Build the Python module" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(FORMSIM_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitizer builds (scripts/test-asan) and libFuzzer targets (scripts/fuzz).
option(FORMSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FORMSIM_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(FORMSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # GCC's sanitizer link turns Debian's default --as-needed off: every
  # library OpenCV's CMake targets name (GDAL, GStreamer, ...: 260 in all)
  # was loaded, and each ASan process spent 0.6 s resolving symbols in them.
  add_link_options(-fsanitize=address,undefined -Wl,--as-needed)
endif()

if(FORMSIM_PYTHON)
  # The module is a shared object that links the static engine.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # Debian's interpreter, whose packages (numpy, pytest) install-deps
  # installs, unless another is named.
  if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(FORMSIM_UI)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc highgui videoio)  # videoio: bench only
  find_package(CLI11 REQUIRED)
  find_package(PNG REQUIRED)
endif()

# Shipped scenes are found through this path by the CLI, tests and benchmarks.
set(FORMSIM_SCENES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/scenes")
set(FORMSIM_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")
# The engine's own headers (physics, control, sensing, planning): tests and
# benchmarks add this root as a private include; nothing else may.
set(FORMSIM_ENGINE_INTERNAL_DIR "${CMAKE_CURRENT_SOURCE_DIR}/engine/internal")

add_subdirectory(engine)
add_subdirectory(scenes)
add_subdirectory(sweep)
if(FORMSIM_UI)
  add_subdirectory(ui)
endif()
if(FORMSIM_PYTHON)
  add_subdirectory(python)
endif()
if(FORMSIM_FUZZ)
  add_subdirectory(fuzz)
endif()

if(FORMSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(FORMSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
