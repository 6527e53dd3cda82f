# Unit tests of the loop's decision cores (no DDS, no clock): transition by transition.
scara_add_test(arbiter_test SOURCES arbiter_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(command_loss_test SOURCES command_loss_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(release_schedule_test SOURCES release_schedule_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(miss_cause_test SOURCES miss_cause_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(fault_schedule_test SOURCES fault_schedule_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(lockstep_wait_test SOURCES lockstep_wait_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(command_writers_test SOURCES command_writers_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(lockstep_resend_test SOURCES lockstep_resend_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(swap_schedule_test SOURCES swap_schedule_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(compute_times_test SOURCES compute_times_test.cpp LIBS scara::loop_core LABELS core)
scara_add_test(period_core_test SOURCES period_core_test.cpp ../support/allocation_counter.cpp
               LIBS scara::period_core scara::scenario LABELS core)
