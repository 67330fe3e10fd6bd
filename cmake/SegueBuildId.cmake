# Run at every build (cmake -P): writes the build identifier, `git describe` of the source tree
# ("0.1.0-12-gc02cbf5-dirty", or the bare commit where there are no tags), into OUTPUT. The file
# is rewritten only when the identifier changes, so an unchanged tree recompiles nothing.
#   -DSOURCE_DIR=<tree> -DOUTPUT=<generated .cpp> -DTEMPLATE=<.cpp.in> -DSEGUE_VERSION=<x.y.z>
set(SEGUE_BUILD_ID "not built from git")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --tags
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE failed ERROR_QUIET)
  if(NOT failed AND described)
    set(SEGUE_BUILD_ID "${described}")
  endif()
endif()
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
