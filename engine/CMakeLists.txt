# formsim_engine: scene model, Box2D physics, controllers, planners, sensing
# and the simulation loop. Box2D, Eigen, yaml-cpp and nlohmann_json only:
# never OpenCV.
file(GLOB_RECURSE FORMSIM_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(formsim_engine STATIC ${FORMSIM_ENGINE_SOURCES})
# include/ is the API (scene, its io, the simulation, frames, metrics);
# internal/ holds the headers shared across the engine's own modules.
target_include_directories(formsim_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${FORMSIM_ENGINE_INTERNAL_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Box2D is private: no public header includes it (scene.hpp's Vec2 is Eigen's).
target_link_libraries(formsim_engine
  PUBLIC Eigen3::Eigen
  PRIVATE box2d::box2d yaml-cpp nlohmann_json::nlohmann_json)
set_target_properties(formsim_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Every engine file includes Eigen through scene.hpp, about 2.5 s of parsing
# per file: the common headers are precompiled once per build instead.
target_precompile_headers(formsim_engine PRIVATE <Eigen/Core> <box2d/box2d.h> <algorithm> <cmath>
                                                 <memory> <string> <vector>)
