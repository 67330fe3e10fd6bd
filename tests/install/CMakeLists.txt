# Segue as users get it: installed under a prefix, an out-of-tree plugin built against that
# install (examples/stick_figure_plugin), and the Debian package. Each script checks what a user
# would see and prints what differs.
set(scripts ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME Install.AnOutOfTreePluginBuildsAgainstTheInstalledSdkAndOpensItsFiles
         COMMAND bash ${scripts}/plugin-against-install.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/examples/stick_figure_plugin ${PROJECT_VERSION})
add_test(NAME Install.TheDebianPackageDeclaresItsDependenciesAndRunsWhereItIsUnpacked
         COMMAND bash ${scripts}/debian-package.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
set_tests_properties(Install.AnOutOfTreePluginBuildsAgainstTheInstalledSdkAndOpensItsFiles
                     Install.TheDebianPackageDeclaresItsDependenciesAndRunsWhereItIsUnpacked
                     PROPERTIES LABELS install TIMEOUT 900
                     # Both install the same build tree; one at a time.
                     RESOURCE_LOCK segue_install)
