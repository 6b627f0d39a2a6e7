# formsim_engine: scene model, Box2D physics, controllers, planners, sensing
# and the simulation loop. Box2D, Eigen, yaml-cpp and nlohmann_json only:
# never OpenCV.
file(GLOB_RECURSE FORMSIM_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(formsim_engine STATIC ${FORMSIM_ENGINE_SOURCES})
# include/ is the API (scene, its io, the simulation, frames, metrics);
# internal/ holds the headers shared across the engine's own modules.
target_include_directories(formsim_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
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

# The installed package: `find_package(formsim)` gives formsim::engine
# (docs/architecture.md, "formsim as a library").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
add_library(formsim::engine ALIAS formsim_engine)
set_target_properties(formsim_engine PROPERTIES EXPORT_NAME engine)
install(TARGETS formsim_engine EXPORT formsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT formsimTargets NAMESPACE formsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/formsim)
configure_package_config_file(formsimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/formsimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/formsim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/formsimConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/formsimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/formsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/formsim)
