#include "agents/robot/spool.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "agents/robot/spool_record.h"

namespace tagfleet::agent {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kPrefix = "spool-";
constexpr std::string_view kSuffix = ".log";

Status Errno(const std::string& what) {
  return UnavailableError(what + ": " + std::strerror(errno));
}

Status SyncDirectory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Errno("opening " + dir.string());
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return rc == 0 ? Status::Ok() : Errno("fsync " + dir.string());
}

StatusOr<std::string> ReadWhole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return UnavailableError("cannot read " + path.string());
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool AllZero(std::string_view bytes) {
  return std::all_of(bytes.begin(), bytes.end(), [](char c) { return c == 0; });
}

// A frame that cannot be read at `offset`: the end of a write a crash cut short, if nothing
// written after it follows (it runs to the end of the file, or what follows was never written:
// zeros a file system leaves for an unwritten extension).
bool LooksTorn(const SpoolFrame& frame, std::string_view rest) {
  switch (frame.status) {
    case SpoolFrameStatus::kTruncated:
      return true;
    case SpoolFrameStatus::kBadLength:
      return AllZero(rest);
    case SpoolFrameStatus::kBadChecksum:
      return frame.frame_bytes == rest.size() ||
             AllZero(rest.substr(std::min(rest.size(), kSpoolFrameHeaderBytes)));
    case SpoolFrameStatus::kOk:
      return false;
  }
  return false;
}

const char* FrameProblem(SpoolFrameStatus s) {
  switch (s) {
    case SpoolFrameStatus::kTruncated:
      return "truncated record";
    case SpoolFrameStatus::kBadLength:
      return "record length out of range";
    case SpoolFrameStatus::kBadChecksum:
      return "record checksum mismatch";
    case SpoolFrameStatus::kOk:
      return "ok";
  }
  return "?";
}

}  // namespace

std::string Spool::SegmentName(uint64_t first_seq) {
  return fmt::format("{}{:020d}{}", kPrefix, first_seq, kSuffix);
}

Spool::~Spool() {
  if (fd_ >= 0) {
    if (!pending_.empty()) (void)Sync();
    ::close(fd_);
  }
}

uint64_t Spool::bytes() const {
  uint64_t total = pending_.size();
  for (const Segment& s : segments_) total += s.bytes;
  return total;
}

StatusOr<std::unique_ptr<Spool>> Spool::Open(const SpoolOptions& options, slam::TagDictionary& tags,
                                             SpoolRecovery* recovery) {
  std::unique_ptr<Spool> spool(new Spool(options));
  SpoolRecovery r;
  std::error_code ec;
  fs::create_directories(options.dir, ec);
  if (ec) return UnavailableError("creating spool " + options.dir.string() + ": " + ec.message());

  std::vector<std::pair<uint64_t, fs::path>> files;
  for (const fs::directory_entry& e : fs::directory_iterator(options.dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(kPrefix) || !name.ends_with(kSuffix)) continue;
    const std::string digits =
        name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
    if (digits.size() != 20 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) {
      return DataLossError(e.path().string() + ": not a spool segment name");
    }
    files.emplace_back(std::stoull(digits), e.path());
  }
  if (ec) return UnavailableError("listing spool " + options.dir.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());

  uint64_t expected_seq = 0;  // 0: not known yet
  std::vector<OutboxMessage> held;
  for (size_t i = 0; i < files.size(); ++i) {
    const auto& [number, path] = files[i];
    const bool newest = i + 1 == files.size();
    TAGFLEET_ASSIGN_OR_RETURN(std::string bytes, ReadWhole(path));
    const std::string file = path.string();
    uint64_t offset = 0;
    bool have_header = false;
    uint64_t valid_end = 0;
    while (offset < bytes.size()) {
      const std::string_view rest = std::string_view(bytes).substr(offset);
      const SpoolFrame frame = ParseSpoolFrame(rest);
      if (frame.status != SpoolFrameStatus::kOk) {
        if (newest && LooksTorn(frame, rest)) {
          spdlog::warn(
              "spool {}: torn tail at offset {} ({}, {} byte(s)), cut off (a crash "
              "during a write leaves this)",
              file, offset, FrameProblem(frame.status), rest.size());
          r.torn_bytes = rest.size();
          break;
        }
        return DataLossError(fmt::format("spool {}: offset {}: {}{}", file, offset,
                                         FrameProblem(frame.status),
                                         newest ? " followed by more data" : ""));
      }
      StatusOr<SpoolRecord> record = DecodeSpoolPayload(frame.payload, options.robot, tags);
      if (!record.ok()) {
        return DataLossError(
            fmt::format("spool {}: offset {}: {}", file, offset, record.status().message()));
      }
      if (!have_header) {
        const auto* h = std::get_if<SpoolHeader>(&*record);
        if (h == nullptr) {
          return DataLossError(fmt::format("spool {}: offset 0: no segment header", file));
        }
        if (h->version != kSpoolFormatVersion) {
          return FailedPreconditionError(
              fmt::format("spool {}: format version {} (this agent reads {})", file, h->version,
                          kSpoolFormatVersion));
        }
        if (h->robot != options.robot) {
          return FailedPreconditionError(fmt::format("spool {} belongs to robot \"{}\", not \"{}\"",
                                                     options.dir.string(), h->robot,
                                                     options.robot));
        }
        if (h->first_seq != number || (expected_seq != 0 && number != expected_seq)) {
          return DataLossError(
              fmt::format("spool {}: offset 0: segment starts at seq {}, expected {}", file,
                          h->first_seq, expected_seq != 0 ? expected_seq : number));
        }
        expected_seq = number;
        have_header = true;
        r.last_odometry_s = h->last_odometry_s;
        r.last_inquiry_s = h->last_inquiry_s;
      } else if (const auto* ack = std::get_if<SpoolAck>(&*record)) {
        r.watermark = std::max(r.watermark, ack->watermark);
      } else if (const auto* m = std::get_if<OutboxMessage>(&*record)) {
        if (SeqOf(*m) != expected_seq) {
          return DataLossError(fmt::format("spool {}: offset {}: seq {} where {} was expected",
                                           file, offset, SeqOf(*m), expected_seq));
        }
        ++expected_seq;
        if (const auto* o = std::get_if<transport::OdometryMsg>(m)) {
          r.last_odometry_s = o->stamp_s;
        } else {
          r.last_inquiry_s = std::get<transport::InquiryMsg>(*m).inquiry.stamp_s;
        }
        held.push_back(*m);
      } else {
        return DataLossError(
            fmt::format("spool {}: offset {}: a second segment header", file, offset));
      }
      offset += frame.frame_bytes;
      valid_end = offset;
    }
    if (!have_header) {
      // Only a crash while the newest segment was being created leaves it without a header; it
      // holds nothing then.
      if (!newest) return DataLossError(fmt::format("spool {}: offset 0: no segment header", file));
      spdlog::warn("spool {}: segment without a header (cut short at creation), removed", file);
      fs::remove(path, ec);
      if (ec) return UnavailableError("removing " + file + ": " + ec.message());
      if (expected_seq == 0) expected_seq = number;
      continue;
    }
    if (valid_end < bytes.size()) {
      if (::truncate(path.c_str(), static_cast<off_t>(valid_end)) != 0) {
        return Errno("truncating " + file);
      }
    }
    spool->segments_.push_back(Segment{number, path, valid_end});
  }
  if (!spool->segments_.empty()) {
    // Segments deleted by trimming held only acknowledged messages.
    r.watermark = std::max(r.watermark, spool->segments_.front().first_seq - 1);
  }
  r.last_seq = expected_seq == 0 ? 0 : expected_seq - 1;
  for (OutboxMessage& m : held) {
    if (SeqOf(m) > r.watermark) r.unacknowledged.push_back(std::move(m));
  }
  spool->appended_seq_ = spool->durable_seq_ = r.last_seq;
  spool->watermark_ = r.watermark;
  spool->last_odometry_s_ = r.last_odometry_s;
  spool->last_inquiry_s_ = r.last_inquiry_s;

  if (spool->segments_.empty()) {
    TAGFLEET_RETURN_IF_ERROR(spool->StartSegment(r.last_seq + 1));
  } else {
    const Segment& last = spool->segments_.back();
    spool->fd_ = ::open(last.path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (spool->fd_ < 0) return Errno("opening " + last.path.string());
    if (r.torn_bytes > 0 && ::fdatasync(spool->fd_) != 0) {
      return Errno("fdatasync " + last.path.string());
    }
  }
  r.segments = spool->segments_.size();
  if (recovery != nullptr) *recovery = std::move(r);
  return spool;
}

Status Spool::StartSegment(uint64_t first_seq) {
  const fs::path path = options_.dir / SegmentName(first_seq);
  std::string bytes;
  AppendSpoolHeader(SpoolHeader{kSpoolFormatVersion, first_seq, last_odometry_s_, last_inquiry_s_,
                                options_.robot},
                    bytes);
  // The watermark goes along, so that trimming the segments before never loses it.
  if (watermark_ > 0) AppendSpoolAck(watermark_, bytes);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Errno("creating " + path.string());
  if (::write(fd, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size()) ||
      ::fdatasync(fd) != 0) {
    const Status s = Errno("writing " + path.string());
    ::close(fd);
    ::unlink(path.c_str());
    return s;
  }
  TAGFLEET_RETURN_IF_ERROR(SyncDirectory(options_.dir));
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  segments_.push_back(Segment{first_seq, path, bytes.size()});
  return Status::Ok();
}

void Spool::Append(const OutboxMessage& message, const slam::TagDictionary& tags) {
  AppendSpoolMessage(message, tags, pending_);
  appended_seq_ = SeqOf(message);
  if (const auto* o = std::get_if<transport::OdometryMsg>(&message)) {
    last_odometry_s_ = o->stamp_s;
  } else {
    last_inquiry_s_ = std::get<transport::InquiryMsg>(message).inquiry.stamp_s;
  }
}

Status Spool::Sync() {
  if (pending_.empty()) return Status::Ok();
  Segment& active = segments_.back();
  size_t written = 0;
  while (written < pending_.size()) {
    const ssize_t n = ::write(fd_, pending_.data() + written, pending_.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  if (written < pending_.size() || ::fdatasync(fd_) != 0) {
    const Status s = Errno("writing spool " + active.path.string());
    // After a failed write or fdatasync the pages may be gone: cut back to what is durable and
    // write the batch again next time.
    if (::ftruncate(fd_, static_cast<off_t>(active.bytes)) != 0) {
      spdlog::error("spool {}: cannot cut back to {} bytes: {}", active.path.string(), active.bytes,
                    std::strerror(errno));
    }
    return s;
  }
  active.bytes += pending_.size();
  pending_.clear();
  durable_seq_ = appended_seq_;
  ++syncs_;
  if (active.bytes >= options_.segment_bytes) {
    TAGFLEET_RETURN_IF_ERROR(StartSegment(appended_seq_ + 1));
    return Trim();
  }
  return Status::Ok();
}

Status Spool::Acknowledge(uint64_t watermark) {
  if (watermark <= watermark_) return Status::Ok();
  watermark_ = watermark;
  AppendSpoolAck(watermark, pending_);
  return Trim();
}

Status Spool::Trim() {
  bool removed = false;
  // segments_[i] holds seqs first_seq .. segments_[i + 1].first_seq - 1.
  while (segments_.size() > 1 && segments_[1].first_seq - 1 <= watermark_) {
    std::error_code ec;
    fs::remove(segments_.front().path, ec);
    if (ec)
      return UnavailableError("removing " + segments_.front().path.string() + ": " + ec.message());
    segments_.erase(segments_.begin());
    removed = true;
  }
  return removed ? SyncDirectory(options_.dir) : Status::Ok();
}

}  // namespace tagfleet::agent
