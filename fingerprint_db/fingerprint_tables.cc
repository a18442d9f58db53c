#include "fingerprint_db/fingerprint_tables.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <thread>

#include "fingerprint_db/gentle_growth.h"
#include "fingerprint_db/varint.h"
#include "slam/similarity/sparse_dot.h"

namespace tagfleet::db {
namespace {

// Counts of one antenna: size, then (tag gap, count) pairs. Tags are strictly increasing, so the
// gaps are small and mostly one byte. Writes at p, which has room for MaxEncodedBytes(counts).
uint8_t* EncodeCounts(const slam::SparseCounts& counts, uint8_t* p) {
  p += EncodeVarint(counts.size(), p);
  slam::TagIndex prev = 0;
  for (const slam::TagCount& c : counts) {
    p += EncodeVarint(c.tag - prev, p);
    p += EncodeVarint(c.count, p);
    prev = c.tag;
  }
  return p;
}

size_t MaxEncodedBytes(const slam::SparseCounts& counts) { return 10 + 10 * counts.size(); }

void DecodeCounts(const uint8_t*& p, slam::SparseCounts& out) {
  const auto n = static_cast<size_t>(ReadVarint(p));
  out.resize(n);
  slam::TagIndex tag = 0;
  for (size_t i = 0; i < n; ++i) {
    tag += static_cast<slam::TagIndex>(ReadVarint(p));
    out[i].tag = tag;
    out[i].count = static_cast<uint32_t>(ReadVarint(p));
  }
}

// Inserts `id` into a list kept sorted by key_of(id); messages arrive nearly in order, so this is
// almost always a push_back.
template <typename KeyOf>
void InsertSorted(std::vector<uint32_t>& ids, uint32_t id, KeyOf key_of) {
  const uint64_t key = key_of(id);
  if (ids.empty() || key_of(ids.back()) < key) {
    PushBackGently(ids, id);
    return;
  }
  auto it = std::lower_bound(ids.begin(), ids.end(), key,
                             [&](uint32_t a, uint64_t k) { return key_of(a) < k; });
  ids.insert(it, id);
}

template <typename KeyOf>
std::optional<uint32_t> FindSorted(const std::vector<uint32_t>& ids, uint64_t key, KeyOf key_of) {
  auto it = std::lower_bound(ids.begin(), ids.end(), key,
                             [&](uint32_t a, uint64_t k) { return key_of(a) < k; });
  if (it == ids.end() || key_of(*it) != key) return std::nullopt;
  return *it;
}

template <typename T>
size_t VectorBytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

std::optional<uint32_t> FingerprintTables::FindRobot(std::string_view id) const {
  auto it = robot_by_id_.find(std::string(id));
  if (it == robot_by_id_.end()) return std::nullopt;
  return it->second;
}

uint32_t FingerprintTables::AddRobot(std::string_view id) {
  assert(!FindRobot(id));
  const auto index = static_cast<uint32_t>(robots_.size());
  Robot robot;
  robot.id = std::string(id);
  robots_.push_back(std::move(robot));
  robot_by_id_.emplace(std::string(id), index);
  std::vector<uint32_t> order(robots_.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](uint32_t a, uint32_t b) { return robots_[a].id < robots_[b].id; });
  for (uint32_t rank = 0; rank < order.size(); ++rank) robots_[order[rank]].rank = rank;
  return index;
}

void FingerprintTables::SetAntennas(size_t num_antennas) {
  assert(num_antennas_ == 0 || num_antennas_ == num_antennas);
  num_antennas_ = num_antennas;
}

uint32_t FingerprintTables::AddInquiry(uint32_t robot, uint64_t seq, double stamp_s,
                                       const slam::Fingerprint& fp) {
  SetAntennas(fp.num_antennas());
  Robot& r = robots_[robot];
  if (!bulk_) {
    const bool inserted = r.messages.Insert(seq);
    assert(inserted);
    (void)inserted;
  }
  const auto id = static_cast<uint32_t>(inquiries_.size());
  size_t bound = 0;
  for (const slam::SparseCounts& counts : fp.antennas) bound += MaxEncodedBytes(counts);
  if (scratch_.size() < bound) scratch_.resize(bound);
  uint8_t* p = scratch_.data();
  ReserveGently(inquiry_norms_, fp.num_antennas());
  if (max_inquiry_total_.size() < fp.num_antennas()) {
    max_inquiry_total_.resize(fp.num_antennas());
    max_inquiry_norm_.resize(fp.num_antennas());
  }
  for (size_t a = 0; a < fp.num_antennas(); ++a) {
    const slam::SparseCounts& counts = fp.antennas[a];
    p = EncodeCounts(counts, p);
    const double norm = slam::SquaredNorm(counts);
    inquiry_norms_.push_back(CompactNorm(norm));
    max_inquiry_total_[a] = std::max(max_inquiry_total_[a], slam::Total(counts));
    max_inquiry_norm_[a] = std::max(max_inquiry_norm_[a], norm);
  }
  const std::span<const uint8_t> encoded(scratch_.data(), static_cast<size_t>(p - scratch_.data()));
  PushBackGently(inquiries_,
                 InquiryEntry{seq, stamp_s, inquiry_arena_.Append(encoded), robot, kNoId});
  InsertSorted(r.inquiries, id, [this](uint32_t i) { return inquiries_[i].seq; });
  for (size_t a = 0; a < fp.num_antennas() && !snapshot_postings_; ++a) {
    if (bulk_) {
      inquiry_index_.CountAntenna(id, a, fp.antennas[a]);
    } else {
      inquiry_index_.AddAntenna(id, a, fp.antennas[a]);
    }
  }
  return id;
}

uint32_t FingerprintTables::AddOdometry(uint32_t robot, uint64_t seq, double stamp_s,
                                        const slam::Pose2& pose) {
  Robot& r = robots_[robot];
  if (!bulk_) {
    const bool inserted = r.messages.Insert(seq);
    assert(inserted);
    (void)inserted;
  }
  const auto id = static_cast<uint32_t>(odometry_.size());
  PushBackGently(odometry_, OdometryEntry{seq, stamp_s, pose.x_m, pose.y_m, pose.theta_rad, robot});
  InsertSorted(r.odometry, id, [this](uint32_t i) { return odometry_[i].seq; });
  return id;
}

std::optional<uint32_t> FingerprintTables::FindInquiry(uint32_t robot, uint64_t seq) const {
  return FindSorted(robots_[robot].inquiries, seq,
                    [this](uint32_t i) { return inquiries_[i].seq; });
}

std::optional<uint32_t> FingerprintTables::FindOdometry(uint32_t robot, uint64_t seq) const {
  return FindSorted(robots_[robot].odometry, seq, [this](uint32_t i) { return odometry_[i].seq; });
}

bool FingerprintTables::BulkHasMessage(uint32_t robot, uint64_t seq) const {
  // Messages mostly come in seq order: a seq above both lists' last is new without a search.
  const Robot& r = robots_[robot];
  const bool above_inquiries = r.inquiries.empty() || inquiries_[r.inquiries.back()].seq < seq;
  const bool above_odometry = r.odometry.empty() || odometry_[r.odometry.back()].seq < seq;
  if (above_inquiries && above_odometry) return false;
  return (!above_inquiries && FindInquiry(robot, seq)) ||
         (!above_odometry && FindOdometry(robot, seq));
}

Status FingerprintTables::LoadPostings(uint32_t index, size_t antenna, slam::TagIndex tag,
                                       std::string_view bytes, uint32_t postings, uint32_t last_doc,
                                       bool continued) {
  if (!bulk_ || !snapshot_postings_) return InvalidArgumentError("posting lists out of place");
  if (postings == 0 && bytes.empty() && !continued) return Status::Ok();  // Nothing to install.
  const std::string where = "posting list for index " + std::to_string(index) + ", antenna " +
                            std::to_string(antenna) + ", tag " + std::to_string(tag);
  if (index > 1 || antenna >= num_antennas_ || tag >= tags_.size()) {
    return InvalidArgumentError(where + ", which do not exist");
  }
  InvertedIndex& ix = index == 0 ? inquiry_index_ : combined_index_;
  const size_t docs = index == 0 ? inquiries_.size() : combined_.size();
  const InvertedIndex::ListCut so_far = ix.ListState(antenna, tag);
  if (continued != (so_far.postings > 0)) {
    return InvalidArgumentError(
        where + (continued ? ": a continued piece of a list never begun" : ": loaded twice"));
  }
  if (postings == 0 ||
      uint64_t{so_far.bytes} + bytes.size() > std::numeric_limits<uint32_t>::max() ||
      !ValidPostingList(bytes, postings, last_doc, !continued, so_far.last_doc, docs)) {
    return InvalidArgumentError(where + " inconsistent with the snapshot's documents");
  }
  if (continued) {
    ix.AppendListPiece(antenna, tag, bytes, postings, last_doc);
  } else {
    ix.LoadList(antenna, tag, bytes, postings, last_doc);
  }
  return Status::Ok();
}

void FingerprintTables::EndSnapshotPostings() {
  snapshot_postings_ = false;
  indexed_inquiries_ = static_cast<uint32_t>(inquiries_.size());
  indexed_combined_ = static_cast<uint32_t>(combined_.size());
}

void FingerprintTables::BeginBulkLoad() {
  assert(inquiries_.empty() && combined_.empty() && odometry_.empty());
  bulk_ = true;
  indexed_inquiries_ = 0;
  indexed_combined_ = 0;
}

Status FingerprintTables::FinishBulkLoad() {
  bulk_ = false;
  snapshot_postings_ = false;
  for (Robot& r : robots_) {
    // Both lists are sorted by seq: merge them into the seq set in increasing order.
    size_t i = 0, o = 0;
    while (i < r.inquiries.size() || o < r.odometry.size()) {
      const uint64_t si = i < r.inquiries.size() ? inquiries_[r.inquiries[i]].seq : UINT64_MAX;
      const uint64_t so = o < r.odometry.size() ? odometry_[r.odometry[o]].seq : UINT64_MAX;
      const uint64_t seq = std::min(si, so);
      if (si == so || !r.messages.Insert(seq)) {
        return InvalidArgumentError("robot " + r.id + " has two messages with seq " +
                                    std::to_string(seq));
      }
      (si < so ? i : o) += 1;
    }
  }
  inquiry_index_.ReserveCounted();
  combined_index_.ReserveCounted();
  // Filling the posting lists is scattered writes, most of the recovery time: each antenna's
  // lists are separate, so antennas are filled on separate threads. Counting above touched every
  // (antenna, tag) that occurs, so no thread resizes a list table.
  auto fill = [this](size_t antenna, size_t* inquiry_postings, size_t* combined_postings) {
    slam::SparseCounts counts;
    for (uint32_t id = indexed_inquiries_; id < inquiries_.size(); ++id) {
      const uint8_t* p = inquiry_arena_.At(inquiries_[id].counts);
      for (size_t a = 0; a <= antenna; ++a) DecodeCounts(p, counts);
      *inquiry_postings += inquiry_index_.AddAntennaBulk(id, antenna, counts);
    }
    for (uint32_t id = indexed_combined_; id < combined_.size(); ++id) {
      const uint8_t* p = combined_arena_.At(combined_[id].data);
      for (size_t a = 0; a <= antenna; ++a) DecodeCounts(p, counts);
      *combined_postings += combined_index_.AddAntennaBulk(id, antenna, counts);
    }
  };
  std::vector<size_t> inquiry_postings(num_antennas_, 0), combined_postings(num_antennas_, 0);
  std::vector<std::thread> threads;
  for (size_t a = 1; a < num_antennas_; ++a) {
    threads.emplace_back(fill, a, &inquiry_postings[a], &combined_postings[a]);
  }
  if (num_antennas_ > 0) fill(0, &inquiry_postings[0], &combined_postings[0]);
  for (std::thread& t : threads) t.join();
  for (size_t a = 0; a < num_antennas_; ++a) {
    inquiry_index_.AddBulkPostingCount(inquiry_postings[a]);
    combined_index_.AddBulkPostingCount(combined_postings[a]);
  }
  return Status::Ok();
}

std::optional<uint32_t> FingerprintTables::FindCombined(uint32_t robot, uint64_t newest_seq) const {
  // Combined fingerprints mostly come in seq order: above the last one, no search.
  const std::vector<uint32_t>& ids = robots_[robot].combined;
  if (ids.empty() || combined_[ids.back()].newest_seq < newest_seq) return std::nullopt;
  return FindSorted(robots_[robot].combined, newest_seq,
                    [this](uint32_t i) { return combined_[i].newest_seq; });
}

uint32_t FingerprintTables::AddCombined(uint32_t robot, const slam::CombinedFingerprint& c,
                                        std::span<const uint32_t> window) {
  SetAntennas(c.num_antennas());
  assert(!window.empty() && inquiries_[window.back()].seq == c.newest_seq);
  const auto id = static_cast<uint32_t>(combined_.size());
  size_t bound = 10 * window.size();
  for (const slam::CombinedAntenna& a : c.antennas) bound += MaxEncodedBytes(a.sums);
  if (scratch_.size() < bound) scratch_.resize(bound);
  uint8_t* p = scratch_.data();
  ReserveGently(combined_norms_, c.num_antennas());
  ReserveGently(combined_totals_, c.num_antennas());
  for (const slam::CombinedAntenna& a : c.antennas) {
    p = EncodeCounts(a.sums, p);
    combined_norms_.push_back(CompactNorm(a.squared_norm));
    combined_totals_.push_back(CompactNorm(static_cast<double>(a.total)));
  }
  // Window ids as signed gaps (zigzag): a robot's inquiries are mostly, not strictly, in id order.
  int64_t prev = 0;
  for (uint32_t inquiry : window) {
    const int64_t gap = static_cast<int64_t>(inquiry) - prev;
    p += EncodeVarint((static_cast<uint64_t>(gap) << 1) ^ static_cast<uint64_t>(gap >> 63), p);
    prev = inquiry;
  }
  const std::span<const uint8_t> encoded(scratch_.data(), static_cast<size_t>(p - scratch_.data()));
  assert(inquiries_[window.front()].seq == c.oldest_seq);
  PushBackGently(combined_,
                 CombinedEntry{c.newest_seq, c.path_length_m, c.term_self_score,
                               combined_arena_.Append(encoded), robot, c.n, window.back()});
  inquiries_[window.back()].newest_of_combined = id;
  InsertSorted(robots_[robot].combined, id, [this](uint32_t i) { return combined_[i].newest_seq; });
  for (size_t a = 0; a < c.num_antennas() && !snapshot_postings_; ++a) {
    if (bulk_) {
      combined_index_.CountAntenna(id, a, c.antennas[a].sums);
    } else {
      combined_index_.AddAntenna(id, a, c.antennas[a].sums);
    }
  }
  return id;
}

void FingerprintTables::DecodeInquiry(uint32_t id, slam::Fingerprint& out) const {
  const uint8_t* p = inquiry_arena_.At(inquiries_[id].counts);
  out.antennas.resize(num_antennas_);
  for (slam::SparseCounts& counts : out.antennas) DecodeCounts(p, counts);
}

uint32_t FingerprintTables::CompactNorm(double squared_norm) {
  return squared_norm < static_cast<double>(kNormTooLarge) ? static_cast<uint32_t>(squared_norm)
                                                           : kNormTooLarge;
}

double FingerprintTables::inquiry_squared_norm(uint32_t id, size_t antenna) const {
  const uint32_t n = inquiry_norms_[static_cast<size_t>(id) * num_antennas_ + antenna];
  if (n != kNormTooLarge) return static_cast<double>(n);
  slam::Fingerprint f;
  DecodeInquiry(id, f);
  return slam::SquaredNorm(f.antennas[antenna]);
}

double FingerprintTables::combined_squared_norm(uint32_t id, size_t antenna) const {
  const uint32_t n = combined_norms_[static_cast<size_t>(id) * num_antennas_ + antenna];
  if (n != kNormTooLarge) return static_cast<double>(n);
  slam::CombinedFingerprint c;
  DecodeCombined(id, c);
  return c.antennas[antenna].squared_norm;
}

uint64_t FingerprintTables::combined_total(uint32_t id, size_t antenna) const {
  const uint32_t n = combined_totals_[static_cast<size_t>(id) * num_antennas_ + antenna];
  if (n != kNormTooLarge) return n;
  slam::CombinedFingerprint c;
  DecodeCombined(id, c);
  return c.antennas[antenna].total;
}

namespace {

// Dot products of an arena entry's per-antenna counts with dense per-antenna weights.
void DotsAt(const uint8_t* p, size_t num_antennas,
            const std::vector<std::vector<uint32_t>>& weights, uint64_t* dots) {
  for (size_t a = 0; a < num_antennas; ++a) {
    const uint32_t* w = weights[a].data();
    const auto n = static_cast<size_t>(ReadVarint(p));
    uint64_t dot = 0;
    slam::TagIndex tag = 0;
    for (size_t i = 0; i < n; ++i) {
      tag += static_cast<slam::TagIndex>(ReadVarint(p));
      dot += ReadVarint(p) * uint64_t{w[tag]};
    }
    dots[a] = dot;
  }
}

}  // namespace

void FingerprintTables::InquiryDots(uint32_t id, const std::vector<std::vector<uint32_t>>& weights,
                                    uint64_t* dots) const {
  DotsAt(inquiry_arena_.At(inquiries_[id].counts), num_antennas_, weights, dots);
}

void FingerprintTables::CombinedDots(uint32_t id, const std::vector<std::vector<uint32_t>>& weights,
                                     uint64_t* dots) const {
  DotsAt(combined_arena_.At(combined_[id].data), num_antennas_, weights, dots);
}

void FingerprintTables::DecodeCombined(uint32_t id, slam::CombinedFingerprint& out) const {
  const CombinedEntry& e = combined_[id];
  const uint8_t* p = combined_arena_.At(e.data);
  out.newest_seq = e.newest_seq;
  out.n = e.n;
  out.path_length_m = e.path_length_m;
  out.term_self_score = e.term_self_score;
  out.antennas.resize(num_antennas_);
  for (size_t a = 0; a < num_antennas_; ++a) {
    DecodeCounts(p, out.antennas[a].sums);
    // The same functions as slam::UpdateSumScalars, which the store checked at put time.
    out.antennas[a].total = slam::Total(out.antennas[a].sums);
    out.antennas[a].squared_norm = slam::SquaredNorm(out.antennas[a].sums);
  }
  // The window's ids follow the sums; the first one (a zigzag gap from 0) is the oldest inquiry.
  const uint64_t z = ReadVarint(p);
  const int64_t first = static_cast<int64_t>(z >> 1) ^ -static_cast<int64_t>(z & 1);
  out.oldest_seq = inquiries_[static_cast<size_t>(first)].seq;
}

void FingerprintTables::DecodeWindow(uint32_t id, std::vector<uint32_t>& inquiry_ids) const {
  const CombinedEntry& e = combined_[id];
  const uint8_t* p = combined_arena_.At(e.data);
  for (size_t a = 0; a < num_antennas_; ++a) {
    const auto n = static_cast<size_t>(ReadVarint(p));
    for (size_t i = 0; i < 2 * n; ++i) ReadVarint(p);
  }
  inquiry_ids.resize(e.n);
  int64_t prev = 0;
  for (uint32_t i = 0; i < e.n; ++i) {
    const uint64_t z = ReadVarint(p);
    const int64_t gap = static_cast<int64_t>(z >> 1) ^ -static_cast<int64_t>(z & 1);
    prev += gap;
    inquiry_ids[i] = static_cast<uint32_t>(prev);
  }
}

TableMemory FingerprintTables::Memory() const {
  TableMemory m;
  m.inquiry_entries = VectorBytes(inquiries_) + VectorBytes(inquiry_norms_);
  m.inquiry_counts = inquiry_arena_.capacity_bytes();
  m.inquiry_postings = inquiry_index_.MemoryBytes();
  m.combined_entries =
      VectorBytes(combined_) + VectorBytes(combined_norms_) + VectorBytes(combined_totals_);
  m.combined_data = combined_arena_.capacity_bytes();
  m.combined_postings = combined_index_.MemoryBytes();
  m.odometry = VectorBytes(odometry_);
  m.per_robot = VectorBytes(robots_);
  for (const Robot& r : robots_) {
    m.per_robot += r.id.capacity() + VectorBytes(r.inquiries) + VectorBytes(r.odometry) +
                   VectorBytes(r.combined) + r.messages.num_intervals() * 48;
  }
  m.tags = tags_.size() * (sizeof(slam::Epc) * 2 + sizeof(slam::TagIndex) + 16);
  return m;
}

void FingerprintTables::ShrinkToFit() {
  inquiries_.shrink_to_fit();
  inquiry_norms_.shrink_to_fit();
  odometry_.shrink_to_fit();
  combined_.shrink_to_fit();
  combined_norms_.shrink_to_fit();
  combined_totals_.shrink_to_fit();
  for (Robot& r : robots_) {
    r.inquiries.shrink_to_fit();
    r.odometry.shrink_to_fit();
    r.combined.shrink_to_fit();
  }
  inquiry_index_.ShrinkToFit();
  combined_index_.ShrinkToFit();
}

}  // namespace tagfleet::db
