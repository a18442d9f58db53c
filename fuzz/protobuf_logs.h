#ifndef TAGFLEET_FUZZ_PROTOBUF_LOGS_H_
#define TAGFLEET_FUZZ_PROTOBUF_LOGS_H_

#include <google/protobuf/stubs/logging.h>

namespace tagfleet::fuzz {

// Protobuf logs every string field with invalid UTF-8 that it refuses; the failed parse is what
// counts, and the log lines would slow the fuzzer down.
inline void SilenceProtobufLogs() { google::protobuf::SetLogHandler(nullptr); }

}  // namespace tagfleet::fuzz

#endif  // TAGFLEET_FUZZ_PROTOBUF_LOGS_H_
