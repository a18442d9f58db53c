#include "transport/testing/raw_sample_writer.h"

#include <cstdio>
#include <vector>

#include "tagfleet.h"
#include "transport/codecs.h"
#include "transport/conversions.h"
#include "transport/robot_partition.h"
#include "transport/typed_writer.h"

namespace tagfleet::transport::testing {

using Inq = Codec<InquiryMsg>;
using Odo = Codec<OdometryMsg>;

struct RawSampleWriter::Writers {
  TypedWriter<Inq::Wire> inquiries;
  TypedWriter<Odo::Wire> odometry;
};

RawSampleWriter::RawSampleWriter(std::unique_ptr<Writers> writers) : writers_(std::move(writers)) {}
RawSampleWriter::~RawSampleWriter() = default;

StatusOr<std::unique_ptr<RawSampleWriter>> RawSampleWriter::Create(const Participant& participant,
                                                                   const std::string& partition,
                                                                   const std::string& bound_to) {
  const std::string robot_partition = RobotPartition(partition, bound_to);
  TAGFLEET_ASSIGN_OR_RETURN(
      auto inquiries, TypedWriter<Inq::Wire>::Create(participant, Inq::Descriptor(), Inq::kTopic,
                                                     Inq::Qos(), robot_partition));
  TAGFLEET_ASSIGN_OR_RETURN(
      auto odometry, TypedWriter<Odo::Wire>::Create(participant, Odo::Descriptor(), Odo::kTopic,
                                                    Odo::Qos(), robot_partition));
  return std::unique_ptr<RawSampleWriter>(new RawSampleWriter(
      std::make_unique<Writers>(Writers{std::move(inquiries), std::move(odometry)})));
}

Status RawSampleWriter::WaitForReaders(uint32_t count, std::chrono::milliseconds timeout) const {
  TAGFLEET_RETURN_IF_ERROR(writers_->inquiries.WaitForReaders(count, timeout));
  return writers_->odometry.WaitForReaders(count, timeout);
}

Status RawSampleWriter::Write(const RawOdometry& o) {
  tagfleet_wire_Odometry s{};
  std::snprintf(s.robot, sizeof s.robot, "%s", o.robot.c_str());
  s.seq = o.seq;
  s.stamp_s = o.stamp_s;
  s.x_m = o.x_m;
  s.y_m = o.y_m;
  s.theta_rad = o.theta_rad;
  return writers_->odometry.Write(s);
}

Status RawSampleWriter::Write(const RawInquiry& q) {
  std::vector<tagfleet_wire_TagRead> reads(q.reads);
  for (size_t i = 0; i < q.reads; ++i) {
    std::snprintf(reads[i].epc, sizeof reads[i].epc, "3034F87DE4000000%08X",
                  static_cast<unsigned>(q.first_epc + i));
    if (!q.epc.empty()) std::snprintf(reads[i].epc, sizeof reads[i].epc, "%s", q.epc.c_str());
    reads[i].count = q.count;
  }
  tagfleet_wire_AntennaReads antenna{};
  std::snprintf(antenna.name, sizeof antenna.name, "%s", q.antenna.c_str());
  antenna.reads = {static_cast<uint32_t>(q.reads), static_cast<uint32_t>(q.reads), reads.data(),
                   false};
  tagfleet_wire_Inquiry s{};
  std::snprintf(s.robot, sizeof s.robot, "%s", q.robot.c_str());
  s.seq = q.seq;
  s.stamp_s = q.stamp_s;
  s.antennas = {1, 1, &antenna, false};
  return writers_->inquiries.Write(s);
}

using Req = Codec<InventoryRequestMsg>;

struct RawRequestWriter::Writer {
  TypedWriter<Req::Wire> requests;
};

RawRequestWriter::RawRequestWriter(std::unique_ptr<Writer> writer) : writer_(std::move(writer)) {}
RawRequestWriter::~RawRequestWriter() = default;

StatusOr<std::unique_ptr<RawRequestWriter>> RawRequestWriter::Create(const Participant& participant,
                                                                     const std::string& partition) {
  TAGFLEET_ASSIGN_OR_RETURN(
      auto requests, TypedWriter<Req::Wire>::Create(participant, Req::Descriptor(), Req::kTopic,
                                                    Req::Qos(), partition));
  return std::unique_ptr<RawRequestWriter>(
      new RawRequestWriter(std::make_unique<Writer>(Writer{std::move(requests)})));
}

Status RawRequestWriter::WaitForReaders(uint32_t count, std::chrono::milliseconds timeout) const {
  return writer_->requests.WaitForReaders(count, timeout);
}

Status RawRequestWriter::Write(const InventoryRequestMsg& request) {
  InventoryRequestWire holder;
  TAGFLEET_RETURN_IF_ERROR(ToWire(request, &holder));
  return writer_->requests.Write(holder.sample);
}

}  // namespace tagfleet::transport::testing
