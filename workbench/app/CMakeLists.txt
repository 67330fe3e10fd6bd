# segue-workbench: Qt 5 widgets over segue_render and core. Widgets call controllers;
# controllers run core algorithms on worker threads and hand results back through signals.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Concurrent)
find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 InteractionStyle ChartsCore
             ViewsContext2D RenderingContextOpenGL2)

set(CMAKE_AUTOMOC ON)

# Everything but main(): the GUI tests drive these classes directly.
add_library(segue_workbench_app STATIC
  CaptureFileFilters.cpp
  CaptureView.cpp
  DevicePreview.cpp
  GraphPlayer.cpp
  GraphPlayerView.cpp
  HeatmapWidget.cpp
  JobSlot.cpp
  MainWindow.cpp
  MotionGraphJob.cpp
  MotionGraphPanel.cpp
  MotionGraphView.cpp
  OpenGlProbe.cpp
  ParametersPanel.cpp
  PipelineParameters.cpp
  PlotsPanel.cpp
  ProgressIndicator.cpp
  ReestimationController.cpp
  RecordDialog.cpp
  ReestimationJob.cpp
  GuiTaskQueue.cpp
  ScreenshotRunner.cpp
  SessionController.cpp
  SessionPanel.cpp
  SimilarityJob.cpp
  SimilarityPanel.cpp
  TimelinePanel.cpp
  TimelineStrips.cpp
  TransitionCurves.cpp
  TransitionPreview.cpp
  TransitionPreviewPanel.cpp)
target_include_directories(segue_workbench_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(segue_workbench_app PUBLIC
  segue_render segue_session segue_plugin segue_analysis segue_cloud segue_animation
  Qt5::Widgets Qt5::Concurrent VTK::GUISupportQt VTK::RenderingOpenGL2 VTK::InteractionStyle
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContextOpenGL2)
segue_target_warnings(segue_workbench_app)
vtk_module_autoinit(TARGETS segue_workbench_app MODULES VTK::GUISupportQt VTK::RenderingOpenGL2
                    VTK::InteractionStyle VTK::RenderingContextOpenGL2)

add_executable(segue-workbench main.cpp)
target_link_libraries(segue-workbench PRIVATE segue_workbench_app)
segue_target_warnings(segue-workbench)
