# What `cmake --install` puts under a prefix, and the Debian package made of it (cpack -G DEB):
#   bin/segue, bin/segue-workbench          the programs
#   lib/segue/plugins/segue_*.so            the plugins (found beside the programs: ../lib/...)
#   lib/<arch>/OpenNI2/Drivers/             the virtual camera, where Debian's OpenNI2 loads
#                                           drivers when the prefix is /usr (plugins/openni2)
#   include/segue/, <libdir>/segue/*.a      the SDK: core's headers and static libraries
#   <libdir>/cmake/Segue/                   find_package(Segue)
#   share/segue/sample_sessions/            the sample sessions' recipes (segue synth --recipe)
#   share/doc/segue/                        README and docs
include(CMakePackageConfigHelpers)

set(SEGUE_INSTALL_PLUGIN_DIR lib/segue/plugins)
set(SEGUE_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Segue)

install(TARGETS segue RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(TARGET segue-workbench)
  install(TARGETS segue-workbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT runtime PATTERN screenshots EXCLUDE)

install(EXPORT SegueTargets NAMESPACE Segue:: DESTINATION ${SEGUE_INSTALL_CMAKE_DIR}
        COMPONENT sdk)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/SegueConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/SegueConfig.cmake
                              INSTALL_DESTINATION ${SEGUE_INSTALL_CMAKE_DIR}
                              PATH_VARS SEGUE_INSTALL_PLUGIN_DIR)
# A plugin is refused by a core of another layout (docs/plugins.md), so a minor release is the
# compatibility boundary.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/SegueConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/SegueConfig.cmake ${PROJECT_BINARY_DIR}/SegueConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/SeguePlugin.cmake
        DESTINATION ${SEGUE_INSTALL_CMAKE_DIR} COMPONENT sdk)

# --- the Debian package: everything above, dependencies from the programs' and plugins' links
# (dpkg-shlibdeps) plus what the SDK's CMake package finds.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME segue)
set(CPACK_PACKAGE_VENDOR "Segue")
set(CPACK_PACKAGE_CONTACT "Segue maintainers <segue@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "Record people with a Kinect-class sensor, repair and re-estimate their skeletons, "
       "measure motion similarity, build motion graphs and preview transitions. Command line "
       "(segue), Qt workbench (segue-workbench), importer and exporter plugins, an OpenNI2 "
       "virtual camera, and the SDK for plugins of one's own (find_package(Segue)).")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Building plugins against the SDK needs these headers and the tools; running Segue does not.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "cmake, g++, pkg-config, libeigen3-dev, libpng-dev, nlohmann-json3-dev, libzip-dev, "
    "libtinygltf-dev")
set(CPACK_STRIP_FILES ON)
include(CPack)
