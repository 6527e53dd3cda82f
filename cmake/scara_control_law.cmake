# scara_add_control_law(<name> SOURCES <file>... [LINK_LIBRARIES <target>...])
#
# Builds a control-law plugin: a MODULE library lib<name>.so whose sources define one
# TrackingController class and export it with SCARA_CONTROL_LAW_PLUGIN (scara/controller/law_plugin.hpp).
# Every process loads it with --law-plugin FILE or SCARA_LAW_PLUGINS (docs/control-laws.md).
# The same function serves the project's own test plugins and, through find_package(scara_fadsc),
# a law built out of the tree (examples/pd_gravity_law).
#
# The library links scara::controller_core (the law interface; its static archive contributes only
# what the law calls, e.g. the nominal model) and anything in LINK_LIBRARIES. Symbols are hidden
# except the entry point, and --no-undefined makes a missing symbol a link error here rather than a
# dlopen error in a running deployment.
function(scara_add_control_law name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;LINK_LIBRARIES")
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "scara_add_control_law(${name}): SOURCES is required (the law's .cpp files)")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "scara_add_control_law(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS} "
                        "(it takes SOURCES and LINK_LIBRARIES)")
  endif()
  if(NOT TARGET scara::controller_core)
    message(FATAL_ERROR "scara_add_control_law(${name}): scara::controller_core is not defined; "
                        "call find_package(scara_fadsc CONFIG REQUIRED) first")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE scara::controller_core ${ARG_LINK_LIBRARIES})
  target_compile_features(${name} PRIVATE cxx_std_20)
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${name} PRIVATE LINKER:--no-undefined)
endfunction()
