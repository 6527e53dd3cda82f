# report.json: its provenance and docs/report.schema.json (docs/report-schema.md).
scara_add_test(provenance_test SOURCES provenance_test.cpp LIBS scara::provenance scara::monitor_report LABELS report)

# Real reports validated against the schema by python3-jsonschema, run by the Debian interpreter
# (/usr/bin/python3 has the Debian packages; a pyenv python3 on PATH usually has not).
set(SCARA_REPORT_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "python3 with python3-jsonschema, for the report tests")
set(report_test ${SCARA_REPORT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report_provenance_test.py
                --build-dir ${PROJECT_BINARY_DIR} --eigen-version ${Eigen3_VERSION}
                --compiler-version ${CMAKE_CXX_COMPILER_VERSION} --cmake ${CMAKE_COMMAND})
add_test(NAME ReportSchema.Inproc COMMAND ${report_test} InprocReport WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME ReportSchema.BuildCommitScript COMMAND ${report_test} BuildCommitScript
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ReportSchema.Inproc ReportSchema.BuildCommitScript PROPERTIES LABELS report TIMEOUT 120)

# The lockstep run over Fast DDS: DDS domain 199 (of nobody else's), run alone like the other
# multi-process tests.
if(TARGET scara_plant)
  find_package(fastrtps REQUIRED)
  add_test(NAME ReportSchema.Lockstep
           COMMAND ${report_test} --domain 199 --fastdds-version ${fastrtps_VERSION} LockstepReport
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(ReportSchema.Lockstep PROPERTIES LABELS "report;dds" TIMEOUT 180 RUN_SERIAL TRUE)
  # The realtime clock's report (domain 226).
  add_test(NAME ReportSchema.Realtime COMMAND ${report_test} --domain 226 RealtimeReport
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(ReportSchema.Realtime PROPERTIES LABELS "report;dds" TIMEOUT 180 RUN_SERIAL TRUE)
endif()

# One run record: Metrics <-> loop::RunFigures through a real serialization, one report writer.
if(TARGET scara_run_figures_msg)
  scara_add_test(run_record_test SOURCES run_record_test.cpp
                 LIBS scara::run_figures_msg scara::monitor_report LABELS report)
endif()
