# deploy/sweep end to end against this build's scara_inproc (label sweep; in-process, no DDS).
add_test(NAME Sweep.EndToEnd
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "sweep_test.py" -v)
set_tests_properties(Sweep.EndToEnd PROPERTIES LABELS sweep TIMEOUT 300
                     ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
# deploy/sweep on Dask: a scheduler and two workers on 127.0.0.1, and the default LocalCluster
# (issue 29 item 1); deploy/tune (item 2); deploy/studies (item 3).
add_test(NAME Sweep.Dask
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "dask_test.py" -v)
add_test(NAME Sweep.Tune
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "tune_test.py" -v)
add_test(NAME Sweep.Studies
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "studies_test.py" -v)
set_tests_properties(Sweep.Dask Sweep.Tune Sweep.Studies PROPERTIES LABELS sweep TIMEOUT 900
                     ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
