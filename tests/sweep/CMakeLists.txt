# deploy/sweep end to end against this build's scara_inproc (label sweep; in-process, no DDS).
add_test(NAME Sweep.EndToEnd
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "sweep_test.py" -v)
set_tests_properties(Sweep.EndToEnd PROPERTIES LABELS sweep TIMEOUT 300
                     ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
