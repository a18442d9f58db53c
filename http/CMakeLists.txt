# The HTTP front ends of the nodes (docs/http.md): one server wrapper over Debian's cpp-httplib
# with the limits every node applies (body size, timeouts, keep-alive, worker threads), the
# listen-address syntax and the JSON reply helpers. The mapper, the inventory and the agent
# mount their own routes on it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
tagfleet_library(tagfleet_http ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_common PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json spdlog::spdlog
  Threads::Threads)
