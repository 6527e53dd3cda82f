# An out-of-tree control law: PD plus gravity compensation on the nominal model, built against the
# installed scara_fadsc package alone (README.md):
#   cmake -S examples/pd_gravity_law -B build-law -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-law        # -> build-law/libpd_gravity.so
cmake_minimum_required(VERSION 3.22)
project(pd_gravity_law LANGUAGES CXX)

find_package(scara_fadsc 0.1 CONFIG REQUIRED)

# The law's class and its SCARA_CONTROL_LAW_PLUGIN line; scara::model for the nominal G(q).
scara_add_control_law(pd_gravity SOURCES pd_gravity_law.cpp LINK_LIBRARIES scara::model)
