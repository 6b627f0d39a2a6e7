# libFuzzer targets; only with -DFORMSIM_FUZZ=ON and a compiler that
# supports -fsanitize=fuzzer (clang). scripts/fuzz configures, builds and runs.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] FORMSIM_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)

if(NOT FORMSIM_HAVE_LIBFUZZER)
  message(WARNING "FORMSIM_FUZZ: ${CMAKE_CXX_COMPILER_ID} does not support -fsanitize=fuzzer "
                  "(configure with CXX=clang++); no fuzz targets")
  return()
endif()

# Coverage feedback from the engine's code (the loader and validator live
# there); yaml-cpp and Box2D are prebuilt and uninstrumented.
target_compile_options(formsim_engine PRIVATE -fsanitize=fuzzer-no-link)

add_executable(scene_fuzz scene_fuzz.cpp)
target_link_libraries(scene_fuzz PRIVATE formsim_engine)
target_compile_options(scene_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(scene_fuzz PRIVATE -fsanitize=fuzzer)
