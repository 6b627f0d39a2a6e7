# The one scene registry: shipped scene files and programmatic scene builders,
# shared by the CLI, the tests and the benchmarks.
add_library(formsim_scenes STATIC registry.cpp generator.cpp traps_generator.cpp families_generator.cpp)
target_include_directories(formsim_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(formsim_scenes PUBLIC formsim_engine)
target_compile_definitions(formsim_scenes PRIVATE FORMSIM_SCENES_DIR="${FORMSIM_SCENES_DIR}")
