# segue_render: VTK only, no Qt. Figures (heatmaps, plots) and capture scenes, offscreen
# PNG/SVG/PDF export; used by the CLI and the GUI alike.
find_package(VTK REQUIRED COMPONENTS
  ChartsCore            # line, bar and 2D-histogram charts
  CommonColor
  CommonCore
  CommonDataModel
  IOExportGL2PS         # SVG with text kept as text
  IOExportPDF           # PDF with embedded images (heatmap cells)
  IOImage               # PNG writer
  IOOggTheora           # animation videos (.ogv; Debian's VTK has no FFMPEG writer)
  InteractionStyle      # the default interactor style a context view asks for
  RenderingContext2D
  RenderingContextOpenGL2
  RenderingCore
  RenderingFreeType
  RenderingGL2PSOpenGL2
  RenderingOpenGL2
  ViewsContext2D)

add_library(segue_render STATIC
  src/AnimationExport.cpp
  src/CaptureScene.cpp
  src/CharacterScene.cpp
  src/ColorMap.cpp
  src/ContextExport.cpp
  src/Figure.cpp
  src/Heatmap.cpp
  src/HeatmapSvg.cpp
  src/Plot.cpp
  src/ScenePolyData.cpp)
target_include_directories(segue_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(segue_render PUBLIC segue_capture segue_synth VTK::CommonCore VTK::CommonDataModel
                      PRIVATE ${VTK_LIBRARIES} OpenMP::OpenMP_CXX)
segue_target_warnings(segue_render)
segue_target_optimised(segue_render)
# Registers the OpenGL and font back ends (VTK's object factories) in whatever links this.
vtk_module_autoinit(TARGETS segue_render MODULES ${VTK_LIBRARIES})
