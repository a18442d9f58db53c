# CLI11 is header-only; common/cli.h holds the command-line conventions of every executable.
tagfleet_library(tagfleet_common ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS spdlog::spdlog fmt::fmt Threads::Threads CLI11::CLI11)
