# Runs the built `segue` program as a user would and checks its output and exit codes.
segue_add_test(test_cli_info SOURCES InfoCommandTest.cpp
               LIBS segue_capture segue_session segue_synth nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_info PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_info segue)
segue_add_test(test_cli_transition SOURCES TransitionCommandTest.cpp
               LIBS segue_capture segue_skeleton nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_transition PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_transition segue)
segue_add_test(test_cli_graph SOURCES GraphCommandTest.cpp
               LIBS segue_analysis segue_capture nlohmann_json::nlohmann_json LABELS io)
target_include_directories(test_cli_graph PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/analysis)
target_compile_definitions(test_cli_graph PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_graph segue)
segue_add_test(test_cli_similarity SOURCES SimilarityCommandTest.cpp
               LIBS segue_analysis segue_capture LABELS io)
target_compile_definitions(test_cli_similarity PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_similarity segue)
segue_add_test(test_cli_analyze SOURCES AnalyzeCommandTest.cpp
               LIBS segue_synth segue_session nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_analyze PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_analyze segue)
segue_add_test(test_cli_reestimate SOURCES ReestimateCommandTest.cpp
               LIBS segue_synth nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_reestimate PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_reestimate segue)
if(SEGUE_OPENNI2_ROOT)
  set(importEnvironment ENVIRONMENT "LD_LIBRARY_PATH=${SEGUE_OPENNI2_ROOT}")
endif()
segue_add_test(test_cli_import SOURCES ImportCommandTest.cpp LIBS segue_capture segue_session LABELS io
               ${importEnvironment})
target_compile_definitions(test_cli_import PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
if(SEGUE_OPENNI2_ROOT)
  target_compile_definitions(test_cli_import PRIVATE SEGUE_VIRTUAL_CAMERA_AVAILABLE)
  add_dependencies(test_cli_import segue_virtual_camera)
endif()
add_dependencies(test_cli_import segue segue_all_plugins)
segue_add_test(test_cli_export SOURCES ExportCommandTest.cpp LIBS segue_capture segue_plugin
               LABELS io)
target_compile_definitions(test_cli_export PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>"
                           SEGUE_BUILD_PLUGIN_FOLDER="${PROJECT_BINARY_DIR}/plugins")
add_dependencies(test_cli_export segue segue_all_plugins)
segue_add_test(test_cli_parameters SOURCES ParametersCommandTest.cpp
               LIBS segue_capture nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_parameters PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_parameters segue)
segue_add_test(test_cli_recognize SOURCES RecognizeCommandTest.cpp
               LIBS segue_capture segue_animation nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_recognize PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_recognize segue)
segue_add_test(test_cli_replace SOURCES ReplaceCaptureTest.cpp LIBS segue_capture LABELS io)
target_compile_definitions(test_cli_replace PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_replace segue)
segue_add_test(test_cli_unreadable_depth SOURCES UnreadableDepthTest.cpp LIBS segue_capture
               LABELS io)
target_compile_definitions(test_cli_unreadable_depth PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_unreadable_depth segue)
segue_add_test(test_cli_fit SOURCES FitCommandTest.cpp
               LIBS segue_synth segue_capture nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_fit PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_fit segue)
segue_add_test(test_cli_animate SOURCES AnimateCommandTest.cpp
               LIBS segue_synth segue_session segue_cloud nlohmann_json::nlohmann_json LABELS io)
target_compile_definitions(test_cli_animate PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_animate segue)
segue_add_test(test_cli_corpus SOURCES CorpusCommandTest.cpp
               LIBS segue_analysis segue_capture nlohmann_json::nlohmann_json LABELS io)
target_include_directories(test_cli_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/analysis)
target_compile_definitions(test_cli_corpus PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
if(SEGUE_WITH_MPI)
  target_compile_definitions(test_cli_corpus PRIVATE SEGUE_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(test_cli_corpus segue segue_all_plugins)
segue_add_test(test_cli_numpy SOURCES NumpyArchivesTest.cpp
               LIBS segue_analysis segue_capture segue_session segue_plugin
                    nlohmann_json::nlohmann_json
               LABELS io)
target_include_directories(test_cli_numpy PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/analysis)
target_compile_definitions(test_cli_numpy PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_cli_numpy segue segue_all_plugins)
