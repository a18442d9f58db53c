tagfleet_library(tagfleet_common ${CMAKE_CURRENT_SOURCE_DIR} DEPS spdlog::spdlog fmt::fmt Threads::Threads)
