// Calibration files (tagfleet calibrate): magic, then a protobuf CalibrationFile.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/protobuf_logs.h"
#include "io/calibration_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tagfleet::fuzz::SilenceProtobufLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)tagfleet::io::ParseCalibrationBytes(bytes, "calibration.bin");
  return 0;
}
