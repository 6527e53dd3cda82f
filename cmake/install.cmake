# `cmake --install build --prefix P` (docs/building.md "Installing"):
#   P/bin/                                the executables
#   P/include/scara/<component>/          the cores' headers
#   P/lib/                                the cores' static libraries
#   P/lib/cmake/scara_fadsc/              the CMake package: find_package(scara_fadsc CONFIG)
#                                         gives scara::model, scara::controller_core, ...
#   P/share/scara_fadsc/deploy/           deploy/ as in the repository (launcher, dds, scenarios, ...)
#   P/share/scara_fadsc/idl/              the wire types
#   P/libexec/scara_fadsc/                the executables again (relative symlinks into P/bin) at
#                                         their build-tree paths, e.g. components/nodes/plant/scara_plant
#   P/share/scara_fadsc/build             -> ../../libexec/scara_fadsc
# The deploy scripts take their binaries from <build dir>/<path in the build tree> and their
# configuration from the folder above deploy/, with <that folder>/build as the default build dir;
# the libexec tree and the `build` link make the installed scripts run unchanged, so that
# P/share/scara_fadsc/deploy/launch works from the prefix without a flag.
# Only the pure cores are exported; the DDS node libraries stay build-internal.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SCARA_PACKAGE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/scara_fadsc)
set(SCARA_PACKAGE_DATA_DIR ${CMAKE_INSTALL_DATADIR}/scara_fadsc)
set(SCARA_PACKAGE_LIBEXEC_DIR ${CMAKE_INSTALL_LIBEXECDIR}/scara_fadsc)

# Every core and the folder of its headers. scara::common and scara::monitor_report are exported
# too: the others link scara::common, and the report writer is a core (Eigen + nlohmann_json).
set(SCARA_EXPORTED_CORES
    scara_common:components/common
    scara_model:components/model
    scara_trajgen_core:components/trajgen
    scara_plant_core:components/plant
    scara_controller_core:components/controller
    scara_controller_runner:components/controller
    scara_loop_core:components/loop
    scara_period_core:components/loop
    scara_monitor_core:components/monitor
    scara_monitor_report:components/monitor
    scara_scenario:components/scenario
    scara_inproc_loop:components/inproc)

set(SCARA_EXPORTED_TARGETS "")
set(SCARA_HEADER_DIRS "")
foreach(entry IN LISTS SCARA_EXPORTED_CORES)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 target)
  list(GET entry 1 folder)
  # scara_model is exported as scara::model, the name the build tree's ALIAS gives it.
  string(REGEX REPLACE "^scara_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  list(APPEND SCARA_EXPORTED_TARGETS ${target})
  list(APPEND SCARA_HEADER_DIRS ${PROJECT_SOURCE_DIR}/${folder}/include/)
endforeach()
list(REMOVE_DUPLICATES SCARA_HEADER_DIRS)

install(TARGETS ${SCARA_EXPORTED_TARGETS} EXPORT scara_fadscTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${SCARA_HEADER_DIRS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT scara_fadscTargets NAMESPACE scara:: DESTINATION ${SCARA_PACKAGE_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/scara_fadscConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/scara_fadscConfig.cmake
                              INSTALL_DESTINATION ${SCARA_PACKAGE_CMAKE_DIR}
                              PATH_VARS SCARA_PACKAGE_DATA_DIR)
# 0.x: a minor version may change the cores' interfaces, so only the same major.minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/scara_fadscConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/scara_fadscConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/scara_fadscConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/scara_control_law.cmake
        DESTINATION ${SCARA_PACKAGE_CMAKE_DIR})

# Executables: those this configuration builds (the DDS and Cyclone ones are optional).
set(SCARA_INSTALLED_EXECUTABLES "")
foreach(executable scara_inproc scara_paper_tables scara_plant scara_controller scara_trajgen scara_monitor
                   scara_dashboard_feed scara_cyclone_controller scara_cyclone_observer)
  if(TARGET ${executable})
    list(APPEND SCARA_INSTALLED_EXECUTABLES ${executable})
  endif()
endforeach()
install(TARGETS ${SCARA_INSTALLED_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/ DESTINATION ${SCARA_PACKAGE_DATA_DIR}/deploy USE_SOURCE_PERMISSIONS
        PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE
        # The dashboard page's uPlot goes with it (deploy/dashboard serves it); playwright-core only
        # drives the browser tests of this tree.
        PATTERN playwright-core EXCLUDE PATTERN .bin EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/idl/scara_msgs.idl DESTINATION ${SCARA_PACKAGE_DATA_DIR}/idl)

# The build-tree layout under libexec: one relative symlink per executable, so the prefix can move.
foreach(executable IN LISTS SCARA_INSTALLED_EXECUTABLES)
  get_target_property(binary_dir ${executable} BINARY_DIR)
  file(RELATIVE_PATH build_tree_dir ${PROJECT_BINARY_DIR} ${binary_dir})
  set(link_dir ${SCARA_PACKAGE_LIBEXEC_DIR}/${build_tree_dir})
  file(RELATIVE_PATH link_target /${link_dir} /${CMAKE_INSTALL_BINDIR}/${executable})
  install(CODE "
    set(link_dir \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${link_dir}\")
    file(MAKE_DIRECTORY \"\${link_dir}\")
    message(STATUS \"Installing: \${link_dir}/${executable} -> ${link_target}\")
    file(CREATE_LINK \"${link_target}\" \"\${link_dir}/${executable}\" SYMBOLIC)")
endforeach()
file(RELATIVE_PATH build_link_target /${SCARA_PACKAGE_DATA_DIR} /${SCARA_PACKAGE_LIBEXEC_DIR})
install(CODE "
  set(build_link \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${SCARA_PACKAGE_DATA_DIR}/build\")
  message(STATUS \"Installing: \${build_link} -> ${build_link_target}\")
  file(CREATE_LINK \"${build_link_target}\" \"\${build_link}\" SYMBOLIC)")
