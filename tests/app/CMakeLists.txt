# GUI tests: the real workbench widgets under a private Xvfb (tests/support/run-with-display.sh),
# driven through their controllers, keyboard and mouse.
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
set(CMAKE_CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tests/support/run-with-display.sh)
segue_add_test(test_app_workbench
  SOURCES main.cpp WorkbenchTest.cpp JobSlotTest.cpp SimilarityPanelTest.cpp
          ScreenshotTest.cpp AnalysisPanelsTest.cpp
  LIBS segue_workbench_app segue_synth Qt5::Test
  LABELS gui)
target_compile_definitions(test_app_workbench PRIVATE
  SEGUE_APP_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
