# segue_target_optimised(<target>): the product's code (core, render, plugins) is compiled at
# -O3 in every optimised build type, so the build the tests run and the one ./scripts/run.sh runs
# are as fast as the release preset where it counts. GCC 12's -O2 vectorises only loops that
# need no remainder, which left the DistPose/DistMotion kernels scalar and the `ci` build 5-10x
# slower than `release` on similarity, self-loops and graphs. Assertions stay as the build type
# sets them (on in `ci`); Debug and sanitizer builds stay unoptimised for debugging.
function(segue_target_optimised target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:RelWithDebInfo>:-O3>)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 at -O3 reports std::string's own memcpy in operator+ as overlapping (GCC bug
    # 105329): a false positive inside libstdc++ that -Werror would turn into a failed build.
    target_compile_options(${target} PRIVATE $<$<CONFIG:RelWithDebInfo>:-Wno-restrict>)
  endif()
endfunction()
