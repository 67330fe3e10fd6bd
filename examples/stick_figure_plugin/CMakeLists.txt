# A Segue importer plugin built outside Segue's tree, against an installed Segue:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<Segue's prefix> && cmake --build build
#   SEGUE_PLUGIN_PATH=$PWD/build segue info wave.stick
cmake_minimum_required(VERSION 3.22)
project(StickFigurePlugin LANGUAGES C CXX)

find_package(Segue 0.1 REQUIRED)

# segue_stick_figure.so: links Segue::plugin_api, exports only the SEGUE_PLUGIN entry point.
segue_add_plugin_module(stick_figure StickFigurePlugin.cpp)
install(TARGETS stick_figure LIBRARY DESTINATION ${Segue_PLUGIN_DIR})
