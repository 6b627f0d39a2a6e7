include(GoogleTest)
file(GLOB FORMSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(formsim_tests ${FORMSIM_TEST_SOURCES})
target_link_libraries(formsim_tests PRIVATE formsim_ui formsim_scenes formsim_engine GTest::gtest_main
                                    nlohmann_json::nlohmann_json yaml-cpp PNG::PNG)
target_compile_definitions(formsim_tests PRIVATE
  FORMSIM_SCENES_DIR="${FORMSIM_SCENES_DIR}"
  FORMSIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  FORMSIM_BINARY="$<TARGET_FILE:formsim>")
add_dependencies(formsim_tests formsim)
# The suite's own code only drives the engine; it compiles much faster
# unoptimised, and CI builds it twice: -O1 in Release (the engine is -O3),
# -O0 in the sanitizer build (the engine is -O1 there).
target_compile_options(formsim_tests PRIVATE $<$<CONFIG:Release>:-O1> $<$<CONFIG:Debug>:-O0>)
# GoogleTest's and Eigen's headers cost about 5 s of parsing in each of the
# suite's files: precompiled once.
target_precompile_headers(formsim_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <string> <vector>)
gtest_discover_tests(formsim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The interactive editor driven with xdotool in a virtual X server;
# skipped (exit 77) when Xvfb, xdotool or imagemagick is missing.
add_test(NAME editor_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/editor_xvfb_test.sh $<TARGET_FILE:formsim>)
set_tests_properties(editor_xvfb PROPERTIES LABELS "xvfb;ui" SKIP_RETURN_CODE 77 TIMEOUT 120)

# The soak run: 10^6 steps, opt-in with `ctest -L soak`; scripts/test
# leaves it out (-LE soak). Under the unit label Soak.* skips itself.
add_test(NAME soak COMMAND formsim_tests --gtest_filter=Soak.*)
set_tests_properties(soak PROPERTIES LABELS soak ENVIRONMENT FORMSIM_SOAK=1 TIMEOUT 3600)
