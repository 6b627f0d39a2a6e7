include(GoogleTest)
# Two executables: the engine's tests link no OpenCV and run without the UI;
# the UI's and the CLI's (which drive the formsim binary) need it.
set(FORMSIM_UI_TESTS bad_scenes cli determinism editor_model results robustness talk_video talk_video_cli ui)
file(GLOB FORMSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(FORMSIM_ENGINE_TEST_SOURCES ${FORMSIM_TEST_SOURCES})
set(FORMSIM_UI_TEST_SOURCES)
foreach(name IN LISTS FORMSIM_UI_TESTS)
  list(REMOVE_ITEM FORMSIM_ENGINE_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cpp)
  list(APPEND FORMSIM_UI_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cpp)
endforeach()

# The suite's own code only drives the engine; it compiles much faster
# unoptimised, and CI builds it twice: -O1 in Release (the engine is -O3),
# -O0 in the sanitizer build (the engine is -O1 there). GoogleTest's and
# Eigen's headers cost about 5 s of parsing in each file: precompiled once.
function(formsim_test_target target)
  # The suite tests the engine's parts too, through their private headers
  # (which include Box2D).
  target_include_directories(${target} PRIVATE ${FORMSIM_ENGINE_INTERNAL_DIR})
  target_link_libraries(${target} PRIVATE box2d::box2d)
  target_compile_definitions(${target} PRIVATE
    FORMSIM_SCENES_DIR="${FORMSIM_SCENES_DIR}"
    FORMSIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1> $<$<CONFIG:Debug>:-O0>)
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <Eigen/Core> <string> <vector>)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

add_executable(formsim_engine_tests ${FORMSIM_ENGINE_TEST_SOURCES})
target_link_libraries(formsim_engine_tests PRIVATE formsim_sweep formsim_scenes formsim_engine GTest::gtest_main
                                           nlohmann_json::nlohmann_json yaml-cpp)
formsim_test_target(formsim_engine_tests)

# The soak run: 10^6 steps, opt-in with `ctest -L soak`; scripts/test
# leaves it out (-LE soak). Under the unit label Soak.* skips itself.
add_test(NAME soak COMMAND formsim_engine_tests --gtest_filter=Soak.*)
set_tests_properties(soak PROPERTIES LABELS soak ENVIRONMENT FORMSIM_SOAK=1 TIMEOUT 3600)

# Every C++ file follows .clang-format; skipped (exit 77) without clang-format.
add_test(NAME format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300)

# A planner registered by a program of its own (examples/custom_planner): the
# example is built and run here, and its planner's file is linked into a
# registry test of its own, so that the engine suite's planners stay the
# shipped ones.
add_subdirectory(${PROJECT_SOURCE_DIR}/examples/custom_planner
                 ${CMAKE_CURRENT_BINARY_DIR}/custom_planner_example)
add_executable(formsim_planner_registry_tests custom_planner/planner_registry_test.cpp
                                              ${PROJECT_SOURCE_DIR}/examples/custom_planner/beeline_planner.cpp)
target_link_libraries(formsim_planner_registry_tests PRIVATE formsim_engine GTest::gtest_main)
target_compile_definitions(formsim_planner_registry_tests PRIVATE
                           FORMSIM_BINARY="$<TARGET_FILE:custom_planner>")
target_include_directories(formsim_planner_registry_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(formsim_planner_registry_tests custom_planner)
formsim_test_target(formsim_planner_registry_tests)

if(NOT FORMSIM_UI)
  return()
endif()
add_executable(formsim_tests ${FORMSIM_UI_TEST_SOURCES})
target_link_libraries(formsim_tests PRIVATE formsim_ui formsim_scenes formsim_engine GTest::gtest_main
                                    nlohmann_json::nlohmann_json yaml-cpp PNG::PNG)
target_compile_definitions(formsim_tests PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>")
add_dependencies(formsim_tests formsim)
formsim_test_target(formsim_tests)

# The interactive editor driven with xdotool in a virtual X server;
# skipped (exit 77) when Xvfb, xdotool or imagemagick is missing.
add_test(NAME editor_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/editor_xvfb_test.sh $<TARGET_FILE:formsim>)
set_tests_properties(editor_xvfb PROPERTIES LABELS "xvfb;ui" SKIP_RETURN_CODE 77 TIMEOUT 120)

# The Python module's tests (pytest), against the CLI when it is built.
if(FORMSIM_PYTHON)
  set(formsim_python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  if(FORMSIM_UI)
    list(APPEND formsim_python_env "FORMSIM_BIN=$<TARGET_FILE:formsim>")
  endif()
  add_test(NAME python COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES ENVIRONMENT "${formsim_python_env}" LABELS python)
endif()
# `cmake --install` into a scratch prefix gives an importable formsim.
if(FORMSIM_PYTHON)
  add_test(NAME python_install
           COMMAND sh -c "rm -rf \"$1\" && \"${CMAKE_COMMAND}\" --install \"${CMAKE_BINARY_DIR}\" --prefix \"$1\" >/dev/null && cd / && PYTHONPATH=\"$1/${FORMSIM_PYTHON_INSTALL_DIR}\" \"${PYTHON_EXECUTABLE}\" -c 'import formsim, sys; assert formsim.__file__.startswith(sys.argv[1]); assert formsim.run(\"open-field\")[\"reached_goal\"]' \"$1\"" _ ${CMAKE_BINARY_DIR}/install-check)
  set_tests_properties(python_install PROPERTIES LABELS python RESOURCE_LOCK cmake_install)
endif()

# find_package(formsim) from a project of its own, against `cmake --install`.
add_test(NAME package_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(package_consumer PROPERTIES LABELS package RESOURCE_LOCK cmake_install)
