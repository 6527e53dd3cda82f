# The installed prefix (label install; docs/building.md "Installing"). Install.Prefix installs
# this build into build/test-runs/install/staged and moves it to .../prefix, so that nothing
# can depend on the path it was installed to; the other tests use that prefix only:
#   Install.Consumer        tests/install/consumer, copied out of the source tree, configured with
#                           CMAKE_PREFIX_PATH=<prefix> alone, built and run (find_package(scara_fadsc))
#   Install.LaunchInproc    <prefix>/share/scara_fadsc/deploy/launch --inproc, no --build-dir
#   Install.LaunchLockstep  the same launcher, multi-process over Fast DDS in lockstep, DDS domain 130
#   Install.PluginExample   examples/pd_gravity_law built against the prefix with CMAKE_PREFIX_PATH
#                           alone, run by the installed launcher in-process and in lockstep (domain 197),
#                           swapped FADSC -> pd_gravity -> FADSC in realtime within the bumpless bound
# It installs what the build has built, so it runs after a full `cmake --build build`.
set(SCARA_INSTALL_TEST_ARGS
    -DSCARA_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DSCARA_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DSCARA_WORK_DIR=${PROJECT_BINARY_DIR}/test-runs/install
    -DSCARA_GENERATOR=${CMAKE_GENERATOR}
    -DSCARA_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DSCARA_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -DSCARA_INSTALL_BINDIR=${CMAKE_INSTALL_BINDIR}
    -DSCARA_INSTALL_LIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DSCARA_INSTALL_INCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
    -DSCARA_INSTALL_DATADIR=${CMAKE_INSTALL_DATADIR}
    -DSCARA_INSTALL_LIBEXECDIR=${CMAKE_INSTALL_LIBEXECDIR}
    -DSCARA_WITH_DDS=$<TARGET_EXISTS:scara_plant>)
set(SCARA_INSTALL_TEST_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)

add_test(NAME Install.Prefix COMMAND ${CMAKE_COMMAND} ${SCARA_INSTALL_TEST_ARGS} -DSCARA_STEP=prefix
                                     -P ${SCARA_INSTALL_TEST_SCRIPT})
set_tests_properties(Install.Prefix PROPERTIES LABELS install TIMEOUT 120 FIXTURES_SETUP scara_installed_prefix)

set(steps Consumer:consumer LaunchInproc:launch-inproc PluginExample:plugin-example)
if(TARGET scara_plant)
  list(APPEND steps LaunchLockstep:launch-lockstep)
endif()
foreach(entry IN LISTS steps)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 step)
  add_test(NAME Install.${name} COMMAND ${CMAKE_COMMAND} ${SCARA_INSTALL_TEST_ARGS} -DSCARA_STEP=${step}
                                        -P ${SCARA_INSTALL_TEST_SCRIPT})
  set_tests_properties(Install.${name} PROPERTIES LABELS install TIMEOUT 300
                                                  FIXTURES_REQUIRED scara_installed_prefix)
  if(name STREQUAL "PluginExample")
    set_tests_properties(Install.${name} PROPERTIES RUN_SERIAL TRUE)  # a realtime loop: the machine to itself
  endif()
endforeach()

# deploy/install-deps: --help/--list/--check install nothing, apt only for what is missing
# (apt-get, sudo and dpkg-query replaced on PATH: the real apt-get would install; see the file).
add_test(NAME Install.InstallDeps COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/install_deps_test.py)
set_tests_properties(Install.InstallDeps PROPERTIES LABELS install TIMEOUT 120)
