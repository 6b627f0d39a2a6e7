# formsim_sweep: parameter sweeps (value lists, seeds, combinations, shards),
# running them over threads, their results CSV, manifest and merge, and the
# choice of epsilon. No OpenCV, so the engine's tests cover it; the figures
# are formsim_ui's.
add_library(formsim_sweep STATIC spec.cpp results.cpp epsilon.cpp)
target_include_directories(formsim_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(formsim_sweep PUBLIC formsim_engine PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
