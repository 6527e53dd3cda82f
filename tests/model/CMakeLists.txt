# Model tests: properties of the pure SCARA model library (no DDS), plus an independent
# cross-check of its dynamics against Orocos KDL (liborocos-kdl-dev).

scara_add_test(model_kinematics_test
  SOURCES kinematics_test.cpp
  LIBS scara::model
  LABELS model)

scara_add_test(model_dynamics_test
  SOURCES dynamics_test.cpp
  LIBS scara::model
  LABELS model)

# The Debian orocos_kdl config defines no imported target, only orocos_kdl_LIBRARIES
# (= the plain library name "orocos-kdl") and orocos_kdl_INCLUDE_DIRS.
find_package(orocos_kdl 1.4 REQUIRED)
scara_add_test(model_kdl_comparison_test
  SOURCES kdl_comparison_test.cpp
  LIBS scara::model ${orocos_kdl_LIBRARIES}
  LABELS model)
target_include_directories(model_kdl_comparison_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
