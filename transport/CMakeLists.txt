# RAII over the Cyclone DDS C API, topics and QoS, conversions and validation: the only code that
# sees the generated wire types.
tagfleet_library(tagfleet_transport ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_idl tagfleet_slam_core tagfleet_common CycloneDDS::ddsc spdlog::spdlog fmt::fmt)
