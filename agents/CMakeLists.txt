# The robot agent: library tagfleet_agent (sources, outbox, agent loop), the tagfleet-agent
# executable, its unit tests, and test-only DDS helper programs (agents/robot/testing/).
set(_d ${CMAKE_CURRENT_SOURCE_DIR}/robot)
file(GLOB _srcs CONFIGURE_DEPENDS ${_d}/*.cc)
file(GLOB _tests CONFIGURE_DEPENDS ${_d}/*_test.cc)
list(REMOVE_ITEM _srcs ${_tests} ${_d}/main.cc)

add_library(tagfleet_agent STATIC ${_srcs})
target_include_directories(tagfleet_agent PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(tagfleet_agent PUBLIC tagfleet_transport tagfleet_telemetry tagfleet_sim
  tagfleet_io tagfleet_slam_core spdlog::spdlog fmt::fmt CLI11::CLI11)

add_executable(tagfleet-agent ${_d}/main.cc)
target_link_libraries(tagfleet-agent PRIVATE tagfleet_agent CLI11::CLI11)

if(_tests)
  add_executable(tagfleet_agent_test ${_tests})
  target_link_libraries(tagfleet_agent_test PRIVATE tagfleet_agent GTest::gmock GTest::gtest_main)
  gtest_discover_tests(tagfleet_agent_test DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "TAGFLEET_SOURCE_DIR=${PROJECT_SOURCE_DIR};TAGFLEET_BIN_DIR=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
endif()

# A robot's software streaming into a live agent (docs/live-robots.md): replays a dataset folder,
# or drives a simple loop, as lines on tcp:/unix:/stdout.
add_executable(tagfleet-stream-robot-example ${_d}/examples/stream_robot.cc)
target_link_libraries(tagfleet-stream-robot-example PRIVATE tagfleet_agent CLI11::CLI11)

# Test helpers for tests/fleet_*_test.sh (tagfleet-bad-publisher is transport/testing/'s):
# tagfleet-status-probe (a node's heartbeat counters), tagfleet-forge-ack (the attacker of
# tests/fleet_security_test.sh), tagfleet-fleet-check (judges a run from
# its files with method/'s fleet-run summaries, as the demo does).
foreach(_name status_probe fleet_check forge_ack)
  string(REPLACE "_" "-" _exe "tagfleet-${_name}")
  add_executable(${_exe} ${_d}/testing/${_name}.cc)
  target_link_libraries(${_exe} PRIVATE tagfleet_agent CLI11::CLI11)
endforeach()
target_link_libraries(tagfleet-fleet-check PRIVATE tagfleet_method)

# `tagfleet demo` (tools/demo_*.cc) watches the fleet's heartbeats over DDS: give the CLI the
# agent library (and with it transport) when DDS is there. tools/ is configured before agents/,
# so the target exists here.
if(TARGET tagfleet)
  target_link_libraries(tagfleet PRIVATE tagfleet_agent)
  target_compile_definitions(tagfleet PRIVATE TAGFLEET_HAVE_AGENT=1
    TAGFLEET_DEMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
