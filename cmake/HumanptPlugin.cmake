# humanpt_add_plugin(<name> SOURCES ... LIBS ...)
# Builds the plugin module humanpt_<name>.so into <build>/plugins, where the host looks by default.
function(humanpt_add_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  set(target humanpt_plugin_${name})
  add_library(${target} MODULE ${P_SOURCES})
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME humanpt_${name}
    LIBRARY_OUTPUT_DIRECTORY ${HUMANPT_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../..")
  target_link_libraries(${target} PRIVATE humanpt_core ${P_LIBS})
  install(TARGETS ${target} LIBRARY DESTINATION lib/humanpt/plugins)
endfunction()
