# Image tests of segue_render: pixels, sizes and document structure of written figures.
find_package(VTK REQUIRED COMPONENTS IOImage IOXMLParser)
segue_add_test(test_render_colormap SOURCES ColorMapTest.cpp PaletteTest.cpp LIBS segue_render
               LABELS render)
# Plots, bar charts and heatmaps need no OpenGL: these run with DISPLAY unset (WithoutDisplay.cpp)
# and read PDFs back with poppler-utils.
segue_add_test(test_render_figures SOURCES FigureFormatsTest.cpp HeatmapTest.cpp PlotTest.cpp
               WithoutDisplay.cpp
               LIBS segue_render VTK::IOImage VTK::IOXMLParser LABELS render)
# 3-D scenes render with OpenGL through X, so they run under a private Xvfb when DISPLAY is unset.
set(CMAKE_CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tests/support/run-with-display.sh)
segue_add_test(test_render_scene SOURCES SceneTest.cpp CameraFollowTest.cpp
               LIBS segue_render VTK::IOImage VTK::FiltersCore LABELS render)
# Videos are decoded with FFmpeg's libraries, as a player would.
segue_add_test(test_render_character SOURCES CharacterSceneTest.cpp
               LIBS segue_render VTK::IOImage PkgConfig::FFMPEG LABELS render)
