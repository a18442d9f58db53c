#ifndef TAGFLEET_FUZZ_RECORD_STREAM_INPUT_H_
#define TAGFLEET_FUZZ_RECORD_STREAM_INPUT_H_

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fingerprint_db/record_format.h"

namespace tagfleet::fuzz {

// The input of the record fuzzers: payloads, each after a 2-byte little-endian length. The
// fuzzer frames them with valid checksums, so that mutations reach the record decoder and the
// applier (a crafted record with a valid checksum) instead of stopping at a CRC.
inline std::vector<std::string_view> SplitPayloads(std::string_view in) {
  std::vector<std::string_view> payloads;
  while (in.size() >= 2) {
    const size_t length = static_cast<uint8_t>(in[0]) | (static_cast<uint8_t>(in[1]) << 8);
    in.remove_prefix(2);
    const size_t n = std::min(length, in.size());
    if (n > 0) payloads.push_back(in.substr(0, n));
    in.remove_prefix(n);
  }
  return payloads;
}

inline std::string JoinPayloads(const std::vector<std::string>& payloads) {
  std::string out;
  for (const std::string& p : payloads) {
    const size_t n = std::min<size_t>(p.size(), 0xffff);
    out += static_cast<char>(n & 0xff);
    out += static_cast<char>(n >> 8);
    out.append(p, 0, n);
  }
  return out;
}

// A complete record file (header, then one frame per payload) of `kind`.
inline std::string RecordFile(const std::vector<std::string_view>& payloads, db::FileKind kind,
                              uint64_t file_number) {
  std::string out = db::EncodeFileHeader(db::FileHeader{db::kFormatVersion, kind, file_number});
  // A payload no writer may frame (empty, or over the record limit) is left out.
  for (std::string_view p : payloads) (void)db::AppendFrame(p, out);
  return out;
}

// The file a record fuzzer scans: with first byte 'R' the rest as it is (a raw file, checksums
// and all; empty if shorter than a header, which callers reject before scanning), otherwise
// the input's payloads framed into a file of `kind`.
inline std::string FileFromInput(std::string_view in, db::FileKind kind) {
  if (!in.empty() && in[0] == 'R') {
    return in.size() - 1 >= db::kFileHeaderBytes ? std::string(in.substr(1)) : std::string();
  }
  return RecordFile(SplitPayloads(in), kind, 1);
}

}  // namespace tagfleet::fuzz

#endif  // TAGFLEET_FUZZ_RECORD_STREAM_INPUT_H_
