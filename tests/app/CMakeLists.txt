# GUI tests: the real workbench widgets under a private Xvfb (tests/support/run-with-display.sh),
# driven through their controllers, keyboard and mouse.
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
# Tests in the feature folders include the shared helpers (AppTestSupport.h, ...) from here.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
set(CMAKE_CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tests/support/run-with-display.sh)
segue_add_test(test_app_workbench
  SOURCES main.cpp WorkbenchTest.cpp runtime/JobSlotTest.cpp similarity/SimilarityPanelTest.cpp
          ScreenshotTest.cpp capture/AnalysisPanelsTest.cpp capture/PersonViewTest.cpp
          session/SessionResetTest.cpp LayoutTest.cpp
          plots/SkeletonPlotsTest.cpp
  LIBS segue_workbench_app segue_synth Qt5::Test
  LABELS gui)
target_compile_definitions(test_app_workbench PRIVATE
  SEGUE_APP_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines")

# The motion-graph panel and its graph player, in their own program (a session of its own).
segue_add_test(test_app_motion_graph
  SOURCES main.cpp graph/MotionGraphPanelTest.cpp
  LIBS segue_workbench_app segue_synth Qt5::Test
  LABELS gui)
# Also runs `segue graph` on the panel's session, to compare the two graphs.
target_include_directories(test_app_motion_graph PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_app_motion_graph PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_app_motion_graph segue)
segue_add_test(test_app_transition_preview
  SOURCES main.cpp transition/TransitionPreviewPanelTest.cpp
  LIBS segue_workbench_app segue_synth Qt5::Test
  LABELS gui)

# What the File menu offers: every importer plugin of the build tree.
segue_add_test(test_app_import_filters
  SOURCES main.cpp session/CaptureFileFiltersTest.cpp
  LIBS segue_workbench_app Qt5::Test
  LABELS gui)
target_compile_definitions(test_app_import_filters PRIVATE
  SEGUE_BUILD_PLUGIN_FOLDER="${PROJECT_BINARY_DIR}/plugins")
add_dependencies(test_app_import_filters segue_all_plugins)

# File > Record from device against Segue's virtual camera, found by OpenNI2 in openni2/.
if(SEGUE_OPENNI2_ROOT)
  segue_add_test(test_app_record
    SOURCES main.cpp session/RecordFromDeviceTest.cpp
    LIBS segue_workbench_app Qt5::Test
    LABELS gui ENVIRONMENT "LD_LIBRARY_PATH=${SEGUE_OPENNI2_ROOT}")
  add_dependencies(test_app_record segue_all_plugins segue_virtual_camera)
endif()

# The Response panel with a live person: the virtual camera, found by OpenNI2 in openni2/.
if(SEGUE_OPENNI2_ROOT)
  segue_add_test(test_app_response_live
    SOURCES main.cpp response/ResponseLivePersonTest.cpp
    LIBS segue_workbench_app Qt5::Test
    LABELS gui ENVIRONMENT "LD_LIBRARY_PATH=${SEGUE_OPENNI2_ROOT}")
  add_dependencies(test_app_response_live segue_all_plugins segue_virtual_camera)
endif()

# The Response panel on real MSRC-12 recordings (../shared/data/msrc12_dev).
segue_add_test(test_app_response
  SOURCES main.cpp response/ResponsePanelTest.cpp
  LIBS segue_workbench_app Qt5::Test nlohmann_json::nlohmann_json
  LABELS gui)

# The Corpus panel on a `segue corpus` output of its session's captures.
segue_add_test(test_app_corpus
  SOURCES main.cpp corpus/CorpusPanelTest.cpp
  LIBS segue_workbench_app segue_synth Qt5::Test
  LABELS gui)
target_include_directories(test_app_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_app_corpus PRIVATE SEGUE_CLI_BINARY="$<TARGET_FILE:segue>")
add_dependencies(test_app_corpus segue segue_all_plugins)
