#ifndef TAGFLEET_TRANSPORT_TESTING_RAW_SAMPLE_WRITER_H_
#define TAGFLEET_TRANSPORT_TESTING_RAW_SAMPLE_WRITER_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "common/status.h"
#include "transport/messages.h"
#include "transport/participant.h"

// Test-only: writes inquiry and odometry samples straight onto the wire, past the checks
// Publisher<Msg> makes, for tests of what receivers do with what a well-behaved sender never
// sends. Strings longer than their wire bound are cut to it.
namespace tagfleet::transport::testing {

struct RawOdometry {
  std::string robot;
  uint64_t seq = 0;
  double stamp_s = 0.0;
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
};

// One antenna with `reads` reads of `count` detections each; EPCs distinct and valid unless
// `epc` gives one for all.
struct RawInquiry {
  std::string robot;
  uint64_t seq = 0;
  double stamp_s = 0.0;
  std::string antenna;
  size_t reads = 0;
  uint32_t count = 3;
  std::string epc;  // Every read's EPC; empty: the i-th read is EPC number first_epc + i.
  uint32_t first_epc = 0;
};

class RawSampleWriter {
 public:
  // The writers are in robot `bound_to`'s partition (robot_partition.h): samples naming another
  // robot are what a robot writing as another one sends.
  [[nodiscard]] static StatusOr<std::unique_ptr<RawSampleWriter>> Create(
      const Participant& participant, const std::string& partition, const std::string& bound_to);
  ~RawSampleWriter();

  // Polls until both writers matched `count` readers; kUnavailable on timeout.
  [[nodiscard]] Status WaitForReaders(uint32_t count, std::chrono::milliseconds timeout) const;
  [[nodiscard]] Status Write(const RawOdometry& sample);
  [[nodiscard]] Status Write(const RawInquiry& sample);

 private:
  struct Writers;
  explicit RawSampleWriter(std::unique_ptr<Writers> writers);
  std::unique_ptr<Writers> writers_;
};

// Writes inventory requests and, unlike Publisher, never unregisters them: what a client that
// means to fill the inventory's reader with request instances sends.
class RawRequestWriter {
 public:
  [[nodiscard]] static StatusOr<std::unique_ptr<RawRequestWriter>> Create(
      const Participant& participant, const std::string& partition);
  ~RawRequestWriter();

  [[nodiscard]] Status WaitForReaders(uint32_t count, std::chrono::milliseconds timeout) const;
  [[nodiscard]] Status Write(const InventoryRequestMsg& request);

 private:
  struct Writer;
  explicit RawRequestWriter(std::unique_ptr<Writer> writer);
  std::unique_ptr<Writer> writer_;
};

}  // namespace tagfleet::transport::testing

#endif  // TAGFLEET_TRANSPORT_TESTING_RAW_SAMPLE_WRITER_H_
