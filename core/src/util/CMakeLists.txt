# The build identifier is regenerated at every build; the .cpp changes only with the tree.
set(buildInfo ${CMAKE_CURRENT_BINARY_DIR}/BuildInfo.cpp)
add_custom_target(segue_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${buildInfo}
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/BuildInfo.cpp.in
          -DSEGUE_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/SegueBuildId.cmake
  BYPRODUCTS ${buildInfo}
  COMMENT "" VERBATIM)

segue_add_module(util
  SOURCES Status.cpp NpyWriter.cpp NpzWriter.cpp XmlText.cpp AtomicFile.cpp MemoryBudget.cpp
          CacheFolder.cpp ${buildInfo}
  PRIVATE_LIBS PkgConfig::LIBZIP)
add_dependencies(segue_util segue_build_id)
