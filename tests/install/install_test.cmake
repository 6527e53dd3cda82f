# cmake -DSCARA_STEP=prefix|consumer|launch-inproc|launch-lockstep|plugin-example -D... -P install_test.cmake
# One step of the install tests (tests/install/CMakeLists.txt registers them and passes the
# variables). Every failure ends in FATAL_ERROR naming the step, the command and what was wrong.
cmake_minimum_required(VERSION 3.22)

set(prefix ${SCARA_WORK_DIR}/prefix)
set(data ${prefix}/${SCARA_INSTALL_DATADIR}/scara_fadsc)
set(launcher ${data}/deploy/launch)
set(package_dir ${prefix}/${SCARA_INSTALL_LIBDIR}/cmake/scara_fadsc)
# The installed scripts must find everything from the prefix, never through the caller's build.
unset(ENV{SCARA_BUILD_DIR})

function(fail)
  string(JOIN "" text ${ARGN})
  message(FATAL_ERROR "Install test, step ${SCARA_STEP}: ${text}")
endfunction()

# run(LOG COMMAND...): runs COMMAND in the work folder, output to LOG; fails naming both.
function(run log)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${SCARA_WORK_DIR} RESULT_VARIABLE code
                  OUTPUT_FILE ${log} ERROR_FILE ${log}.err TIMEOUT 240)
  if(NOT code EQUAL 0)
    file(READ ${log} out)
    file(READ ${log}.err err)
    list(JOIN ARGN " " command)
    fail("`${command}` failed (${code}):\n${out}\n${err}")
  endif()
endfunction()

function(read_report path out_var)
  if(NOT EXISTS ${path})
    fail("${path} was not written")
  endif()
  file(READ ${path} json)
  set(${out_var} "${json}" PARENT_SCOPE)
endfunction()

# expect_same_joints(A B WHAT [PERIODS]): the per-joint MAPE, IAE and IAE/T of two report.json of
# PERIODS periods each (default 1000) are equal
# (the same cores on the same input compute the same numbers to the last bit).
function(expect_same_joints path_a path_b what)
  read_report(${path_a} a)
  read_report(${path_b} b)
  string(JSON periods_a GET "${a}" periods)
  string(JSON periods_b GET "${b}" periods)
  set(expected 1000)
  if(ARGC GREATER 3)
    set(expected ${ARGV3})
  endif()
  if(NOT periods_a EQUAL expected OR NOT periods_b EQUAL expected)
    fail("${what}: periods ${periods_a} (${path_a}) and ${periods_b} (${path_b}), expected ${expected} each")
  endif()
  foreach(joint RANGE 3)
    foreach(field mape iae iae_mean)
      string(JSON value_a GET "${a}" joints ${joint} ${field})
      string(JSON value_b GET "${b}" joints ${joint} ${field})
      if(NOT value_a STREQUAL value_b)
        fail("${what}: joint ${joint} ${field} is ${value_a} in ${path_a} but ${value_b} in ${path_b}")
      endif()
    endforeach()
  endforeach()
  string(JSON mape_1 GET "${a}" joints 0 mape)
  message(STATUS "${what}: MAPE, IAE and IAE/T of the 4 joints equal (joint 1 MAPE ${mape_1})")
endfunction()

# build_out_of_tree(SOURCE DIR WHAT): copies SOURCE to DIR/src (outside the source tree: nothing in it
# can reach the repository's headers), configures it in DIR/build with CMAKE_PREFIX_PATH=<prefix>
# alone (package registry off), checks that it found the prefix's package and compiles against no
# repository folder, and builds it.
function(build_out_of_tree source dir what)
  file(COPY ${source}/ DESTINATION ${dir}/src)
  set(configure ${CMAKE_COMMAND} -S ${dir}/src -B ${dir}/build -G ${SCARA_GENERATOR}
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${SCARA_CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix}
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
  if(SCARA_CXX_COMPILER_LAUNCHER)
    list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${SCARA_CXX_COMPILER_LAUNCHER})
  endif()
  run(${dir}/configure.log ${configure})
  file(STRINGS ${dir}/build/CMakeCache.txt found REGEX "^scara_fadsc_DIR:")
  if(NOT found STREQUAL "scara_fadsc_DIR:PATH=${package_dir}")
    fail("${what} found the package elsewhere: '${found}', expected ${package_dir}")
  endif()
  run(${dir}/build.log ${CMAKE_COMMAND} --build ${dir}/build)
  # Every header it compiles against comes from the prefix or the system, never from the
  # repository (whose tree holds the prefix: the test installs into the build folder).
  file(READ ${dir}/build/compile_commands.json commands)
  string(REGEX MATCHALL "(-I|-isystem )[^ \"]+" include_flags "${commands}")
  foreach(flag IN LISTS include_flags)
    string(REGEX REPLACE "^(-I|-isystem )" "" include_dir "${flag}")
    string(FIND "${include_dir}/" "${SCARA_SOURCE_DIR}/" in_source)
    string(FIND "${include_dir}/" "${prefix}/" in_prefix)
    if(in_source EQUAL 0 AND NOT in_prefix EQUAL 0)
      fail("${what} compiles with ${flag}, a folder of the repository, not of the prefix")
    endif()
  endforeach()
endfunction()

# The installed scara_inproc's 1 s FADSC run of the installed default scenario, into DIR.
function(reference_run dir)
  run(${dir}.log ${prefix}/${SCARA_INSTALL_BINDIR}/scara_inproc --scenario default --scenario-dir
      ${data}/deploy/scenarios --controller fadsc --trajectory 1 --duration 1 --quiet --out ${dir})
endfunction()

if(SCARA_STEP STREQUAL "prefix")
  file(REMOVE_RECURSE ${SCARA_WORK_DIR})
  file(MAKE_DIRECTORY ${SCARA_WORK_DIR})
  run(${SCARA_WORK_DIR}/install.log ${CMAKE_COMMAND} --install ${SCARA_BUILD_DIR} --prefix ${SCARA_WORK_DIR}/staged)
  # Moved after installing: a path baked in at install time would now point nowhere.
  file(RENAME ${SCARA_WORK_DIR}/staged ${prefix})

  set(expected
      ${SCARA_INSTALL_BINDIR}/scara_inproc ${SCARA_INSTALL_BINDIR}/scara_paper_tables
      ${SCARA_INSTALL_INCLUDEDIR}/scara/common/types.hpp ${SCARA_INSTALL_INCLUDEDIR}/scara/model/scara_model.hpp
      ${SCARA_INSTALL_INCLUDEDIR}/scara/controller/dsc_controller.hpp
      ${SCARA_INSTALL_INCLUDEDIR}/scara/inproc/closed_loop.hpp ${SCARA_INSTALL_INCLUDEDIR}/scara/monitor/report.hpp
      ${SCARA_INSTALL_LIBDIR}/cmake/scara_fadsc/scara_fadscConfig.cmake
      ${SCARA_INSTALL_LIBDIR}/cmake/scara_fadsc/scara_fadscConfigVersion.cmake
      ${SCARA_INSTALL_LIBDIR}/cmake/scara_fadsc/scara_fadscTargets.cmake
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/launch ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/swap
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/scara_deploy/multiprocess_launch.py
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/dds/fastdds_profiles.xml
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/dds/topics.yaml
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/scenarios/default.yaml
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/scenarios/paper.yaml
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/placement.yaml
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/security/setup
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/deploy/security/governance.xml
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/idl/scara_msgs.idl
      ${SCARA_INSTALL_DATADIR}/scara_fadsc/build/components/inproc/scara_inproc
      ${SCARA_INSTALL_LIBEXECDIR}/scara_fadsc/components/inproc/scara_paper_tables)
  if(SCARA_WITH_DDS)
    foreach(node plant controller trajgen monitor)
      list(APPEND expected ${SCARA_INSTALL_BINDIR}/scara_${node}
                           ${SCARA_INSTALL_LIBEXECDIR}/scara_fadsc/components/nodes/${node}/scara_${node})
    endforeach()
  endif()
  foreach(relative IN LISTS expected)
    if(NOT EXISTS ${prefix}/${relative})  # follows symlinks: a dangling one counts as missing
      fail("${relative} is missing from the installed prefix ${prefix}")
    endif()
  endforeach()
  file(GLOB_RECURSE installed_files ${prefix}/*)
  list(FILTER installed_files INCLUDE REGEX "/__pycache__/|\\.pyc$")
  if(installed_files)
    fail("Python caches were installed: ${installed_files}")
  endif()
  # The package must not name the tree it came from: a consumer elsewhere would read it.
  file(GLOB package_files ${package_dir}/*.cmake)
  foreach(file IN LISTS package_files)
    file(READ ${file} text)
    foreach(tree ${SCARA_SOURCE_DIR} ${SCARA_BUILD_DIR})
      string(FIND "${text}" "${tree}" at)
      if(NOT at EQUAL -1)
        fail("${file} names ${tree}: the package is not relocatable")
      endif()
    endforeach()
  endforeach()
  list(LENGTH expected count)
  message(STATUS "installed into ${prefix}: ${count} expected files present")

elseif(SCARA_STEP STREQUAL "consumer")
  set(dir ${SCARA_WORK_DIR}/consumer)
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  build_out_of_tree(${SCARA_SOURCE_DIR}/tests/install/consumer ${dir} "the consumer")

  run(${dir}/run.log ${dir}/build/scara_consumer 1000 ${dir}/report.json)
  file(READ ${dir}/run.log out)
  message(STATUS "scara_consumer:\n${out}")
  # The scenario folder is the package's scara_fadsc_SCENARIO_DIR: the moved prefix's.
  string(FIND "${out}" "scenario ${data}/deploy/scenarios/default.yaml" at)
  if(at EQUAL -1)
    fail("the consumer did not read the prefix's default scenario ${data}/deploy/scenarios/default.yaml")
  endif()
  reference_run(${dir}/scara_inproc)
  expect_same_joints(${dir}/report.json ${dir}/scara_inproc/report.json
                     "the consumer's closed loop and the installed scara_inproc")

elseif(SCARA_STEP STREQUAL "launch-inproc")
  set(dir ${SCARA_WORK_DIR}/launch-inproc)
  file(REMOVE_RECURSE ${dir})
  # No --build-dir: the launcher takes <prefix>/share/scara_fadsc/build, the installed layout.
  run(${dir}.log ${launcher} --inproc --duration 1 --out ${dir})
  reference_run(${dir}-reference)
  expect_same_joints(${dir}/report.json ${dir}-reference/report.json
                     "the installed launcher --inproc and the installed scara_inproc")

elseif(SCARA_STEP STREQUAL "launch-lockstep")
  set(dir ${SCARA_WORK_DIR}/launch-lockstep)
  file(REMOVE_RECURSE ${dir})
  run(${dir}.log ${launcher} --clock lockstep --duration 1 --domain 130 --out ${dir})
  foreach(log plant controller trajgen monitor)
    if(NOT EXISTS ${dir}/${log}.log)
      fail("the lockstep run from the prefix wrote no ${log}.log into ${dir}")
    endif()
  endforeach()
  # In lockstep the distributed loop computes the in-process run to the last bit (README).
  reference_run(${dir}-reference)
  expect_same_joints(${dir}/report.json ${dir}-reference/report.json
                     "the installed launcher in lockstep over DDS and the installed scara_inproc")

elseif(SCARA_STEP STREQUAL "plugin-example")
  # examples/pd_gravity_law, copied out of the tree and built against the prefix with
  # CMAKE_PREFIX_PATH alone; its law run by the installed launcher in-process and in lockstep,
  # alone and swapped FADSC -> pd_gravity -> FADSC, equal to the last bit, and swapped so in
  # realtime within the bumpless bound (docs/control-laws.md).
  set(dir ${SCARA_WORK_DIR}/plugin-example)
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  build_out_of_tree(${SCARA_SOURCE_DIR}/examples/pd_gravity_law ${dir} "the example")
  set(plugin ${dir}/build/libpd_gravity.so)
  if(NOT EXISTS ${plugin})
    fail("the example's build wrote no ${plugin}")
  endif()
  run(${dir}/list.log ${prefix}/${SCARA_INSTALL_BINDIR}/scara_inproc --law-plugin ${plugin} --list-control-laws)
  file(READ ${dir}/list.log listed)
  string(FIND "${listed}" "pd_gravity\tPD plus gravity compensation" at)
  if(at EQUAL -1)
    fail("the installed scara_inproc does not list the example's law:\n${listed}")
  endif()
  # The swaps join at 1.89 s and 5.03 s and take over 1000 periods later, at 2890 and 6030: where no
  # joint sticks at a velocity reversal for the 500 periods after the switch, so that the bumpless
  # bound (tests/install/expect_bumpless.py, the rule of tests/dds/bumpless_checks.hpp) measures
  # the switch (tests/plugin/law_plugin_test.cpp says why).
  set(swaps --controller fadsc --swap-at 1.89:pd_gravity --swap-at 5.03:fadsc)
  set(bumpless python3 ${SCARA_SOURCE_DIR}/tests/install/expect_bumpless.py)
  set(bumpless_laws ${data}/deploy/scenarios)
  foreach(case alone swaps)
    if(case STREQUAL "alone")
      set(options --controller pd_gravity)
      set(duration 1)
    else()
      set(options ${swaps})
      set(duration 8)
    endif()
    run(${dir}/${case}-inproc.log ${launcher} --inproc --law-plugin ${plugin} ${options} --duration ${duration}
        --out ${dir}/${case}-inproc)
    if(SCARA_WITH_DDS)
      run(${dir}/${case}-lockstep.log ${launcher} --clock lockstep --law-plugin ${plugin} ${options}
          --duration ${duration} --domain 197 --out ${dir}/${case}-lockstep)
      math(EXPR periods "${duration} * 1000")
      expect_same_joints(${dir}/${case}-inproc/report.json ${dir}/${case}-lockstep/report.json
                         "the example's law (${case}) in-process and in lockstep over DDS" ${periods})
    endif()
  endforeach()
  run(${dir}/bumpless-inproc.log ${bumpless} ${dir}/swaps-inproc ${bumpless_laws})
  if(SCARA_WITH_DDS)
    run(${dir}/swaps-realtime.log ${launcher} --clock realtime --law-plugin ${plugin} ${swaps} --duration 8
        --domain 197 --out ${dir}/swaps-realtime)
    read_report(${dir}/swaps-realtime/report.json realtime)
    string(JSON realtime_events LENGTH "${realtime}" arbitration events)
    if(NOT realtime_events EQUAL 2)
      fail("the realtime swap run has ${realtime_events} events, expected 2")
    endif()
    run(${dir}/bumpless-lockstep.log ${bumpless} ${dir}/swaps-lockstep ${bumpless_laws})
    run(${dir}/bumpless-realtime.log ${bumpless} ${dir}/swaps-realtime ${bumpless_laws})
    foreach(mode lockstep realtime)
      file(READ ${dir}/bumpless-${mode}.log bumpless_text)
      message(STATUS "the swaps FADSC -> pd_gravity -> FADSC, ${mode}:\n${bumpless_text}")
    endforeach()
  endif()
  read_report(${dir}/swaps-inproc/report.json swapped)
  string(JSON events LENGTH "${swapped}" arbitration events)
  string(JSON first_to GET "${swapped}" arbitration events 0 to_kind)
  if(NOT events EQUAL 2 OR NOT first_to STREQUAL "pd_gravity")
    fail("the swap run has ${events} events, the first to '${first_to}'; expected 2, the first to pd_gravity")
  endif()

else()
  fail("unknown SCARA_STEP '${SCARA_STEP}' (prefix, consumer, launch-inproc, launch-lockstep, plugin-example)")
endif()
