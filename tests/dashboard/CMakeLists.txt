# The dashboard (docs/dashboard.md), label dashboard: the page in Debian's headless chromium driven
# by playwright-core (deploy/dashboard-web, installed by deploy/install-deps). RUN_SERIAL: a lockstep
# deployment, the dashboard and a browser on 2 cores. Domain 176.
add_test(NAME Dashboard.PageShowsTheLoopAndSwapsToTheStandby
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_dashboard_page.py" -v)
set_tests_properties(Dashboard.PageShowsTheLoopAndSwapsToTheStandby PROPERTIES LABELS dashboard TIMEOUT 600
                     RUN_SERIAL TRUE ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
# A realtime 10 s run with the page open loses no sample, alone and beside stress-ng --cpu 2 (domains 177, 174).
add_test(NAME Dashboard.RealtimeRunsWithThePageOpenLoseNoSample
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_dashboard_realtime.py" -v)
set_tests_properties(Dashboard.RealtimeRunsWithThePageOpenLoseNoSample PROPERTIES LABELS dashboard TIMEOUT 600
                     RUN_SERIAL TRUE ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
# The dashboard's own read-only identity under --secure (domains 230, 231).
add_test(NAME Dashboard.SecureFeedHasAReadOnlyIdentityOfItsOwn
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_dashboard_secure.py" -v)
set_tests_properties(Dashboard.SecureFeedHasAReadOnlyIdentityOfItsOwn PROPERTIES LABELS "dashboard;security"
                     TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
# Bad input refused before anything starts (no DDS entity).
add_test(NAME Dashboard.BadInputIsRefusedBeforeAnythingStarts
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_dashboard_refusals.py" -v)
set_tests_properties(Dashboard.BadInputIsRefusedBeforeAnythingStarts PROPERTIES LABELS dashboard TIMEOUT 120
                     ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}")
