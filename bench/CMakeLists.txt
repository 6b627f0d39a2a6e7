# Google Benchmark programs. Scenes come from the one registry
# (formsim_scenes). `bench/run` runs them and writes bench/results.csv.
set(FORMSIM_BENCHES step scaling planner)
if(FORMSIM_UI)
  list(APPEND FORMSIM_BENCHES render)  # drawing and encoding video
endif()
foreach(name IN LISTS FORMSIM_BENCHES)
  add_executable(formsim_bench_${name} ${name}_bench.cpp)
  # The engine's parts are timed through their private headers (which
  # include Box2D).
  target_include_directories(formsim_bench_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${FORMSIM_ENGINE_INTERNAL_DIR})
  target_link_libraries(formsim_bench_${name} PRIVATE formsim_scenes formsim_engine box2d::box2d benchmark::benchmark)
endforeach()
if(FORMSIM_UI)
  target_link_libraries(formsim_bench_render PRIVATE formsim_ui opencv_videoio)
endif()
add_custom_target(formsim_benches)
foreach(name IN LISTS FORMSIM_BENCHES)
  add_dependencies(formsim_benches formsim_bench_${name})
endforeach()

# CI smoke (label "bench"): every program once, small sizes only, never
# asserting times. GB 1.7 takes --benchmark_min_time as seconds.
if(FORMSIM_BUILD_TESTS)
  set(_small_step "BM_Paper(Step/overlays:[01]|BareBox2DStep|Box2DStepWithCommands)$")
  set(_small_scaling "BM_ScalingStep/agents:(3|30)/obstacles:(10|1000)$")
  set(_small_planner ".")
  set(_small_render "BM_(Draw|SimDrawEncode|Encode|EncodeOpenCvMp4v|EncodeOpenCvH264Trivial)/frames:30/")
  foreach(name IN LISTS FORMSIM_BENCHES)
    add_test(NAME bench_smoke_${name}
             COMMAND formsim_bench_${name} --benchmark_min_time=0.01
                     "--benchmark_filter=${_small_${name}}")
    set_tests_properties(bench_smoke_${name} PROPERTIES LABELS bench TIMEOUT 60)
  endforeach()
endif()
