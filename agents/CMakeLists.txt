# The robot agent: library tagfleet_agent (sources, outbox, agent loop), the tagfleet-agent
# executable, its unit tests, and test-only DDS helper programs (agents/robot/testing/).
set(_d ${CMAKE_CURRENT_SOURCE_DIR}/robot)
file(GLOB _srcs CONFIGURE_DEPENDS ${_d}/*.cc)
file(GLOB _tests CONFIGURE_DEPENDS ${_d}/*_test.cc)
list(REMOVE_ITEM _srcs ${_tests} ${_d}/main.cc)

add_library(tagfleet_agent STATIC ${_srcs})
target_include_directories(tagfleet_agent PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(tagfleet_agent PUBLIC tagfleet_transport tagfleet_sim tagfleet_io
  tagfleet_slam_core spdlog::spdlog fmt::fmt)

add_executable(tagfleet-agent ${_d}/main.cc)
target_link_libraries(tagfleet-agent PRIVATE tagfleet_agent CLI11::CLI11)

if(_tests)
  add_executable(tagfleet_agent_test ${_tests})
  target_link_libraries(tagfleet_agent_test PRIVATE tagfleet_agent GTest::gmock GTest::gtest_main)
  gtest_discover_tests(tagfleet_agent_test DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "TAGFLEET_SOURCE_DIR=${PROJECT_SOURCE_DIR};TAGFLEET_BIN_DIR=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
endif()

# Test helpers: a publisher of malformed samples (tests/fleet_bad_input_test.sh).
file(GLOB _testing CONFIGURE_DEPENDS ${_d}/testing/*.cc)
foreach(_t ${_testing})
  get_filename_component(_name ${_t} NAME_WE)
  string(REPLACE "_" "-" _exe "tagfleet-${_name}")
  add_executable(${_exe} ${_t})
  target_link_libraries(${_exe} PRIVATE tagfleet_agent CLI11::CLI11)
endforeach()
