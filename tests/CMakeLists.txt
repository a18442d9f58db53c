# Multi-process tests: each *_test.sh runs as a CTest test with the build's bin/ directory.
file(GLOB _scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.sh)
foreach(_s ${_scripts})
  get_filename_component(_name ${_s} NAME_WE)
  add_test(NAME ${_name} COMMAND bash ${_s})
  set_tests_properties(${_name} PROPERTIES
    ENVIRONMENT "TAGFLEET_SOURCE_DIR=${PROJECT_SOURCE_DIR};TAGFLEET_BIN_DIR=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
    TIMEOUT 600
    # A script that cannot run here (e.g. no network namespaces) exits 77: skipped, not failed.
    SKIP_RETURN_CODE 77)
endforeach()
# The kill/restart and network-cut tests once more with DDS Security on every process
# (FLEET_SECURE=1, tests/fleet_lib.sh; docs/security.md).
foreach(_name agent_restart_test fleet_mapper_restart_test fleet_netns_test)
  add_test(NAME ${_name}_secured COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.sh)
  set_tests_properties(${_name}_secured PROPERTIES
    ENVIRONMENT "FLEET_SECURE=1;TAGFLEET_SOURCE_DIR=${PROJECT_SOURCE_DIR};TAGFLEET_BIN_DIR=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
    TIMEOUT 600
    SKIP_RETURN_CODE 77)
endforeach()
file(GLOB _subdirs CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d ${_subdirs})
  if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
