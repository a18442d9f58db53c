#include "agents/robot/spool_record.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/crc32c.h"

namespace tagfleet::agent {
namespace {

static_assert(std::endian::native == std::endian::little, "the spool layout is little-endian");

template <class T>
void Put(T v, std::string& out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out.append(bytes, sizeof(T));
}
void PutString(std::string_view s, std::string& out) {
  Put(static_cast<uint16_t>(s.size()), out);
  out.append(s);
}

// Reads the payload front to back; any read past the end marks it bad.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  T Get() {
    T v{};
    if (bytes_.size() < sizeof(T)) {
      ok_ = false;
      bytes_ = {};
      return v;
    }
    std::memcpy(&v, bytes_.data(), sizeof(T));
    bytes_.remove_prefix(sizeof(T));
    return v;
  }
  std::string GetString() {
    const uint16_t n = Get<uint16_t>();
    if (!ok_ || bytes_.size() < n) {
      ok_ = false;
      return {};
    }
    std::string s(bytes_.substr(0, n));
    bytes_.remove_prefix(n);
    return s;
  }
  std::string_view GetBytes(size_t n) {
    if (bytes_.size() < n) {
      ok_ = false;
      return {};
    }
    std::string_view s = bytes_.substr(0, n);
    bytes_.remove_prefix(n);
    return s;
  }
  bool done() const { return ok_ && bytes_.empty(); }

 private:
  std::string_view bytes_;
  bool ok_ = true;
};

void Frame(std::string_view payload, std::string& out) {
  char length[4];
  const uint32_t n = static_cast<uint32_t>(payload.size());
  std::memcpy(length, &n, 4);
  const uint32_t crc = Crc32cExtend(Crc32c(length, 4), payload.data(), payload.size());
  out.append(length, 4);
  Put(crc, out);
  out.append(payload);
}

}  // namespace

void AppendSpoolHeader(const SpoolHeader& header, std::string& out) {
  std::string p = "H";
  Put(header.version, p);
  Put(header.first_seq, p);
  Put(header.last_odometry_s.value_or(std::numeric_limits<double>::quiet_NaN()), p);
  Put(header.last_inquiry_s.value_or(std::numeric_limits<double>::quiet_NaN()), p);
  PutString(header.robot, p);
  Frame(p, out);
}

void AppendSpoolMessage(const OutboxMessage& message, const slam::TagDictionary& tags,
                        std::string& out) {
  std::string p;
  if (const auto* o = std::get_if<transport::OdometryMsg>(&message)) {
    p = "O";
    Put(o->seq, p);
    Put(o->stamp_s, p);
    Put(o->pose.x_m, p);
    Put(o->pose.y_m, p);
    Put(o->pose.theta_rad, p);
  } else {
    const auto& q = std::get<transport::InquiryMsg>(message);
    p = "I";
    Put(q.seq, p);
    Put(q.inquiry.stamp_s, p);
    const auto& antennas = q.inquiry.fingerprint.antennas;
    Put(static_cast<uint16_t>(q.antenna_names.size()), p);
    for (size_t a = 0; a < q.antenna_names.size(); ++a) {
      PutString(q.antenna_names[a], p);
      const slam::SparseCounts empty;
      const slam::SparseCounts& counts = a < antennas.size() ? antennas[a] : empty;
      Put(static_cast<uint32_t>(counts.size()), p);
      for (const slam::TagCount& c : counts) {
        const auto& bytes = tags.epc(c.tag).bytes();
        p.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        Put(c.count, p);
      }
    }
  }
  Frame(p, out);
}

void AppendSpoolAck(uint64_t watermark, std::string& out) {
  std::string p = "A";
  Put(watermark, p);
  Frame(p, out);
}

StatusOr<SpoolRecord> DecodeSpoolPayload(std::string_view payload, const std::string& robot,
                                         slam::TagDictionary& tags) {
  if (payload.empty()) return DataLossError("empty spool record");
  Reader r(payload.substr(1));
  SpoolRecord record;
  switch (payload[0]) {
    case 'H': {
      SpoolHeader h;
      h.version = r.Get<uint32_t>();
      h.first_seq = r.Get<uint64_t>();
      const double odometry_s = r.Get<double>();
      const double inquiry_s = r.Get<double>();
      if (!std::isnan(odometry_s)) h.last_odometry_s = odometry_s;
      if (!std::isnan(inquiry_s)) h.last_inquiry_s = inquiry_s;
      h.robot = r.GetString();
      record = std::move(h);
      break;
    }
    case 'O': {
      transport::OdometryMsg o;
      o.robot = robot;
      o.seq = r.Get<uint64_t>();
      o.stamp_s = r.Get<double>();
      o.pose.x_m = r.Get<double>();
      o.pose.y_m = r.Get<double>();
      o.pose.theta_rad = r.Get<double>();
      record = OutboxMessage(std::move(o));
      break;
    }
    case 'I': {
      transport::InquiryMsg q;
      q.inquiry.robot = robot;
      q.seq = r.Get<uint64_t>();
      q.inquiry.stamp_s = r.Get<double>();
      const uint16_t antennas = r.Get<uint16_t>();
      for (uint16_t a = 0; a < antennas && !r.done(); ++a) {
        q.antenna_names.push_back(r.GetString());
        slam::SparseCounts& counts = q.inquiry.fingerprint.antennas.emplace_back();
        const uint32_t n = r.Get<uint32_t>();
        if (n > payload.size() / 16) return DataLossError("spool inquiry with a bad read count");
        for (uint32_t i = 0; i < n; ++i) {
          const std::string_view epc_bytes = r.GetBytes(12);
          const uint32_t count = r.Get<uint32_t>();
          if (epc_bytes.size() != 12) break;
          std::string hex;
          static constexpr char kHex[] = "0123456789ABCDEF";
          for (unsigned char b : epc_bytes) {
            hex += kHex[b >> 4];
            hex += kHex[b & 15];
          }
          counts.push_back({tags.Intern(*slam::Epc::Parse(hex)), count});
        }
        slam::Canonicalize(counts);
      }
      if (q.antenna_names.size() != antennas) return DataLossError("truncated spool inquiry");
      record = OutboxMessage(std::move(q));
      break;
    }
    case 'A':
      record = SpoolAck{r.Get<uint64_t>()};
      break;
    default:
      return DataLossError("unknown spool record type " + std::to_string(int(payload[0])));
  }
  if (!r.done()) return DataLossError("spool record of the wrong length");
  return record;
}

SpoolFrame ParseSpoolFrame(std::string_view data) {
  SpoolFrame f;
  if (data.size() < kSpoolFrameHeaderBytes) {
    f.status = SpoolFrameStatus::kTruncated;
    return f;
  }
  uint32_t n = 0, crc = 0;
  std::memcpy(&n, data.data(), 4);
  std::memcpy(&crc, data.data() + 4, 4);
  if (n == 0 || n > kMaxSpoolPayloadBytes) {
    f.status = SpoolFrameStatus::kBadLength;
    return f;
  }
  if (data.size() - kSpoolFrameHeaderBytes < n) {
    f.status = SpoolFrameStatus::kTruncated;
    return f;
  }
  f.frame_bytes = kSpoolFrameHeaderBytes + n;
  const std::string_view payload = data.substr(kSpoolFrameHeaderBytes, n);
  if (Crc32cExtend(Crc32c(data.data(), 4), payload.data(), payload.size()) != crc) {
    f.status = SpoolFrameStatus::kBadChecksum;
    return f;
  }
  f.payload = payload;
  return f;
}

}  // namespace tagfleet::agent
