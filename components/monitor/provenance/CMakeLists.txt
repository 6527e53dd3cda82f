# Node side of report.json's "provenance": gathered by the mains that write a report (scara_inproc,
# scara_monitor) and handed to the report writer as data; no core links it.

# The commit the binaries are built from: regenerated on every build (a custom target is always
# out of date), rewritten only when the commit or the dirty flag changed (build_commit.cmake).
set(SCARA_BUILD_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/scara_build_commit.hpp)
add_custom_target(scara_build_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SCARA_BUILD_COMMIT_HEADER}
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_commit.cmake
                  BYPRODUCTS ${SCARA_BUILD_COMMIT_HEADER}
                  COMMENT "Reading the sources' git commit"
                  VERBATIM)

# SHA-256 from OpenSSL's libcrypto: libfastrtps-dev already depends on libssl-dev (for DDS
# Security), so it is on every machine that builds this project, and a vetted digest beats our own.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(scara_provenance src/gather.cpp src/build_commit.cpp)
add_library(scara::provenance ALIAS scara_provenance)
add_dependencies(scara_provenance scara_build_commit)
target_include_directories(scara_provenance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(scara_provenance PUBLIC scara::monitor_core PRIVATE scara::common OpenSSL::Crypto)
scara_set_warnings(scara_provenance)
