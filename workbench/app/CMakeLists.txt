# segue-workbench: Qt 5 widgets over segue_render and core. Widgets call controllers;
# controllers run core algorithms on worker threads and hand results back through signals.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Concurrent)
find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 InteractionStyle ChartsCore
             ViewsContext2D RenderingContextOpenGL2)

set(CMAKE_AUTOMOC ON)

# Everything but main(): the GUI tests drive these classes directly.
add_library(segue_workbench_app STATIC
  # The window and its screenshot runner.
  MainWindow.cpp
  ScreenshotRunner.cpp
  # The GUI runtime: job slots on workers, the task queue back to the GUI thread, progress.
  runtime/GuiTaskQueue.cpp
  runtime/JobSlot.cpp
  runtime/OpenGlProbe.cpp
  runtime/ProgressIndicator.cpp
  # The session: its controller, parameters, capture files and recording.
  session/CaptureFileFilters.cpp
  session/DevicePreview.cpp
  session/ParametersPanel.cpp
  session/PipelineParameters.cpp
  session/RecordDialog.cpp
  session/SessionController.cpp
  session/SessionPanel.cpp
  # One capture: its 3D views, timeline and re-estimation.
  capture/CaptureView.cpp
  capture/ColourLegend.cpp
  capture/ReestimationController.cpp
  capture/ReestimationJob.cpp
  capture/TimelinePanel.cpp
  capture/TimelineStrips.cpp
  # DistMotion heatmaps.
  similarity/HeatmapWidget.cpp
  similarity/SimilarityJob.cpp
  similarity/SimilarityPanel.cpp
  # The motion graph, its view and its player.
  graph/GraphPlayer.cpp
  graph/GraphPlayerView.cpp
  graph/MotionGraphJob.cpp
  graph/MotionGraphPanel.cpp
  graph/MotionGraphView.cpp
  graph/WalkTimeline.cpp
  graph/PlayerClouds.cpp
  # The transition preview.
  transition/PreviewExport.cpp
  transition/PreviewJobs.cpp
  transition/TransitionCurves.cpp
  transition/TransitionPreview.cpp
  transition/TransitionPreviewPanel.cpp
  # The live loop: a capture played as the person, recognised gestures driving the character.
  response/LivePersonFeed.cpp
  response/ResponsePanel.cpp
  response/ResponseSession.cpp
  response/ResponseStrip.cpp
  # A `segue corpus` output: its overview, clips and motion search.
  corpus/CorpusPanel.cpp
  # The Plots panel.
  plots/PlotsPanel.cpp
  plots/SkeletonPlots.cpp)
target_include_directories(segue_workbench_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(segue_workbench_app PUBLIC
  segue_render segue_session segue_plugin segue_analysis segue_cloud segue_fitting segue_skinning
  segue_animation segue_corpus
  Qt5::Widgets Qt5::Concurrent VTK::GUISupportQt VTK::RenderingOpenGL2 VTK::InteractionStyle
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContextOpenGL2)
segue_target_warnings(segue_workbench_app)
vtk_module_autoinit(TARGETS segue_workbench_app MODULES VTK::GUISupportQt VTK::RenderingOpenGL2
                    VTK::InteractionStyle VTK::RenderingContextOpenGL2)

add_executable(segue-workbench main.cpp)
target_link_libraries(segue-workbench PRIVATE segue_workbench_app)
segue_target_warnings(segue-workbench)
