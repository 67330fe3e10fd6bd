# segue_add_plugin_module(<target> <sources>...): a plugin library, segue_<target>.so, built
# as Segue's own are (docs/plugins.md): it links Segue::plugin_api, exports only its entry point
# (SEGUE_PLUGIN) and keeps the core code it carries private, so two plugins never clash.
# Put the result in a folder of SEGUE_PLUGIN_PATH, or in ${Segue_PLUGIN_DIR} to install it.
function(segue_add_plugin_module target)
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE Segue::plugin_api)
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME segue_${target}
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                        POSITION_INDEPENDENT_CODE ON)
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
endfunction()
