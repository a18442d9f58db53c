# Metrics and health of the nodes (docs/metrics.md): the Prometheus text exposition of a node's
# heartbeat counters and latency histograms, and the /metrics, /healthz and /readyz routes that
# the mapper, the agent and the inventory mount on their http::Server.
tagfleet_library(tagfleet_telemetry ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_transport tagfleet_http tagfleet_io tagfleet_common CLI11::CLI11
  nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Threads::Threads)
if(TARGET tagfleet_telemetry_test)
  # The metrics reference (docs/metrics.md) is checked against the tables it is generated from.
  target_compile_definitions(tagfleet_telemetry_test PRIVATE
    TAGFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
