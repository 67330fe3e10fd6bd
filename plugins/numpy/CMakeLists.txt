# NumPy archives of skeleton tracks; the arrays are core's (segue/capture/TrackArchive.h).
segue_add_plugin(numpy SOURCES NumpyExporter.cpp ENTRY NumpyPlugin.cpp)
