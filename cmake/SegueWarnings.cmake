# segue_target_warnings(<target>): the project's warning set, errors when SEGUE_STRICT_WARNINGS.
function(segue_target_warnings target)
  # No -Wnull-dereference: GCC 12 at -O2 reports false positives inside libstdc++ (via CLI11).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wimplicit-fallthrough
                                           # designated initializers may leave members at their defaults
                                           -Wno-missing-field-initializers)
  if(SEGUE_STRICT_WARNINGS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(SEGUE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan Eigen switches to its own aligned allocator, while Debian's PCL (built without it)
  # frees with plain free(): memory one allocates the other frees. glibc's and ASan's malloc
  # both align to 16 bytes, what Eigen needs here (its Debug assert checks).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
