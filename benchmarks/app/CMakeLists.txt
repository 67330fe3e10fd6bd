if(NOT SEGUE_CORE_ONLY)
  segue_add_benchmark(bench_event_loop_stall SOURCES EventLoopStallBenchmark.cpp
                      LIBS segue_workbench_app segue_synth)
  target_include_directories(bench_event_loop_stall PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
  target_compile_definitions(bench_event_loop_stall PRIVATE SEGUE_BINARY_DIR="${PROJECT_BINARY_DIR}")
endif()
if(NOT SEGUE_CORE_ONLY)
  segue_add_benchmark(bench_player_cloud SOURCES PlayerCloudBenchmark.cpp
                      LIBS segue_workbench_app segue_skinning segue_synth)
endif()
