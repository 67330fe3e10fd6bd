# segue_render: VTK and cairo, no Qt. Figures (heatmaps, plots) drawn with cairo and written
# as PNG/SVG/PDF without OpenGL; capture scenes and animations rendered offscreen by VTK; the
# VTK charts of the GUI's live plots. Used by the CLI and the GUI alike.
find_package(VTK REQUIRED COMPONENTS
  ChartsCore            # the GUI's live line and bar charts (PlotChart.h)
  CommonColor
  CommonCore
  CommonDataModel
  IOImage               # PNG frames of 3-D scenes
  IOOggTheora           # animation videos (.ogv; Debian's VTK has no FFMPEG writer)
  InteractionStyle      # the default interactor style a context view asks for
  RenderingContext2D
  RenderingContextOpenGL2
  RenderingCore
  RenderingFreeType
  RenderingOpenGL2
  ViewsContext2D)
# Figures: PNG through an image surface, PDF with text kept as text; neither needs a display.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
# MP4 videos: H.264 through FFmpeg's libraries (libavcodec-dev, libavformat-dev, libswscale-dev).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libavutil libswscale)

add_library(segue_render STATIC
  src/AnimationExport.cpp
  src/CairoCanvas.cpp
  src/CameraFollow.cpp
  src/CaptureScene.cpp
  src/CharacterScene.cpp
  src/ColorMap.cpp
  src/Figure.cpp
  src/FigureAxes.cpp
  src/FigureFile.cpp
  src/Heatmap.cpp
  src/HeatmapFigure.cpp
  src/Mp4Encoder.cpp
  src/Palette.cpp
  src/Plot.cpp
  src/PlotFigure.cpp
  src/ScenePolyData.cpp
  src/SvgCanvas.cpp
  src/WalkAnimationExport.cpp
  src/WindowPng.cpp)
target_include_directories(segue_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(segue_render PUBLIC segue_analysis segue_capture segue_synth segue_skinning
                      nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel
                      PRIVATE ${VTK_LIBRARIES} PkgConfig::CAIRO PkgConfig::FFMPEG OpenMP::OpenMP_CXX)
segue_target_warnings(segue_render)
segue_target_optimised(segue_render)
# Registers the OpenGL and font back ends (VTK's object factories) in whatever links this.
vtk_module_autoinit(TARGETS segue_render MODULES ${VTK_LIBRARIES})
