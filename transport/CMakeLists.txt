# RAII over the Cyclone DDS C API, topics and QoS, conversions and validation: the only code that
# sees the generated wire types. Cyclone and the generated types are private: the headers that
# agents, services and tools include (participant.h, publisher.h, subscriber.h, waitset.h,
# messages.h, ...) name no DDS type, so the generated tagfleet.h does not compile outside
# transport/, and scripts/check_includes.sh refuses <dds/dds.h> there.
tagfleet_library(tagfleet_transport ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam_core tagfleet_common spdlog::spdlog fmt::fmt
  TEST_DEPS tagfleet_idl CycloneDDS::ddsc)
target_link_libraries(tagfleet_transport PRIVATE tagfleet_idl CycloneDDS::ddsc)
# Cyclone's DDS Security plugins: Debian puts them in a directory of their own, off the loader's
# path, so participants name them by full path (participant.cc; docs/security.md).
find_path(TAGFLEET_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
  /usr/local/lib /usr/lib)
if(TAGFLEET_DDS_SECURITY_PLUGIN_DIR)
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/participant.cc APPEND PROPERTY
    COMPILE_DEFINITIONS TAGFLEET_DDS_SECURITY_PLUGIN_DIR="${TAGFLEET_DDS_SECURITY_PLUGIN_DIR}")
else()
  message(STATUS "Cyclone DDS Security plugins not found: participants look them up by name")
endif()

# The wire types as older peers have them (testing/wire_before_tag_state.idl,
# testing/wire_before_tag_change.idl), for wire_compatibility_test.cc.
if(TARGET tagfleet_transport_test)
  foreach(_layout before_tag_state before_tag_change)
    set(_compat_idl ${CMAKE_CURRENT_SOURCE_DIR}/testing/wire_${_layout}.idl)
    tagfleet_check_explicit_extensibility(${_compat_idl})
    idlc_generate(TARGET tagfleet_wire_${_layout} FILES ${_compat_idl})
    target_link_libraries(tagfleet_transport_test PRIVATE tagfleet_wire_${_layout})
  endforeach()
  target_include_directories(tagfleet_transport_test SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
endif()

# Test-only writers of malformed wire samples, for tests of what receivers do with what a
# well-behaved sender never sends: RawSampleWriter (library) and tagfleet-bad-publisher
# (tests/fleet_bad_input_test.sh).
add_library(tagfleet_transport_testing STATIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/raw_sample_writer.cc)
target_link_libraries(tagfleet_transport_testing PUBLIC tagfleet_transport
  PRIVATE tagfleet_idl CycloneDDS::ddsc)
add_executable(tagfleet-bad-publisher ${CMAKE_CURRENT_SOURCE_DIR}/testing/bad_publisher.cc)
target_link_libraries(tagfleet-bad-publisher PRIVATE tagfleet_transport tagfleet_idl
  CycloneDDS::ddsc CLI11::CLI11)
