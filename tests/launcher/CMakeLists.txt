# deploy/launch and its library (deploy/scara_deploy), label launcher. Python's stdlib unittest, run with the
# Debian python3 (it has python3-yaml). The unit tests (test_*.py) need neither a build nor DDS;
# the acceptance tests (acceptance_*.py) run the real launcher and scara_inproc of this build. No
# test here starts a DDS node (a refused run starts nothing; domain 189 if one ever did).
set(SCARA_LAUNCHER_PYTHON /usr/bin/python3)
add_test(NAME Launcher.Unit
         COMMAND ${SCARA_LAUNCHER_PYTHON} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py" -v)
set_tests_properties(Launcher.Unit PROPERTIES LABELS launcher TIMEOUT 120)

# name -> acceptance file: the help lists every option and every script answers --help; a bad --set
# (and other bad input) is refused before any process starts; scara_inproc --check; the tracking
# table of both modes.
foreach(pair "HelpListsEveryOptionAndEveryScriptAnswersHelp:acceptance_help"
             "BadInputIsRefusedBeforeAnyProcessStarts:acceptance_refusals"
             "InprocCheckValidatesWithoutRunning:acceptance_check"
             "MultiProcessTableIsTheInprocTable:acceptance_table")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 file)
  add_test(NAME Launcher.${name}
           COMMAND ${SCARA_LAUNCHER_PYTHON} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "${file}.py" -v)
  set_tests_properties(Launcher.${name} PROPERTIES LABELS launcher TIMEOUT 300
                       ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()
