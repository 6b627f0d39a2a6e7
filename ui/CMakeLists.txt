# formsim_ui: OpenCV renderer, video sink, plots (the sweep's figures among
# them) and the interactive editor.
# It reads engine frames; it never touches Box2D.
# The MP4 writer uses FFmpeg's libraries directly (OpenCV 4.6 cannot choose
# libx264's preset): Debian's libavcodec-dev libavformat-dev libavutil-dev
# libswscale-dev, found with pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
file(GLOB_RECURSE FORMSIM_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(formsim_ui STATIC ${FORMSIM_UI_SOURCES})
target_include_directories(formsim_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formsim_ui PUBLIC formsim_engine formsim_scenes formsim_sweep opencv_core opencv_imgproc
                                        opencv_highgui
                                 PRIVATE yaml-cpp nlohmann_json::nlohmann_json PNG::PNG
                                         Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(formsim_ui SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(formsim_ui PRIVATE FORMSIM_ASSETS_DIR="${FORMSIM_ASSETS_DIR}"
                                              FORMSIM_MP4_MODULE_PATH="$<TARGET_FILE:formsim_mp4>")
# OpenCV's and Eigen's headers cost about 4.5 s of parsing per file: precompiled once.
target_precompile_headers(formsim_ui PRIVATE <opencv2/core.hpp> <opencv2/imgproc.hpp> <Eigen/Core>
                                             <string> <vector>)

# The MP4 writer as a module that formsim_ui loads with dlopen on the first
# video (src/mp4_module.cpp), next to the formsim program: libav's ~110
# libraries cost every process ~0.08 s at startup otherwise.
add_library(formsim_mp4 MODULE ${CMAKE_CURRENT_SOURCE_DIR}/mp4/libav_encoder.cpp)
target_include_directories(formsim_mp4 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formsim_mp4 PRIVATE PkgConfig::FFMPEG)
set_target_properties(formsim_mp4 PROPERTIES PREFIX "lib" OUTPUT_NAME formsim_mp4
                                             LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(formsim_ui formsim_mp4)

file(GLOB FORMSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(formsim ${FORMSIM_APP_SOURCES})
target_link_libraries(formsim PRIVATE formsim_ui CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(formsim PRIVATE FORMSIM_VERSION="${PROJECT_VERSION}")

# CLI11 is header-only and every command file uses it: compiled separately,
# each file spent ~17 s of GCC's time generating the same CLI11 code. One
# translation unit for the program (CMake's unity build) does it once.
set_target_properties(formsim PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
# The program is glue (options, files, progress) around the libraries, which
# keep -O3: at -O1 its one translation unit compiles in half the time (85 s
# -> 40 s), the longest single step of the build. In the sanitizer build
# (Debug) it compiles unoptimised, as the tests do.
target_compile_options(formsim PRIVATE $<$<CONFIG:Release>:-O1> $<$<CONFIG:Debug>:-O0>)
