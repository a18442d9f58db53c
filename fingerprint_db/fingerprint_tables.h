#ifndef TAGFLEET_FINGERPRINT_DB_FINGERPRINT_TABLES_H_
#define TAGFLEET_FINGERPRINT_DB_FINGERPRINT_TABLES_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/byte_arena.h"
#include "fingerprint_db/inverted_index.h"
#include "fingerprint_db/seq_set.h"
#include "fingerprint_db/varint.h"
#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"
#include "slam/core/tag_dictionary.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::db {

inline constexpr uint32_t kNoId = 0xFFFFFFFFu;

// Fixed-size part of a stored inquiry; its counts live varint-encoded in an arena.
struct InquiryEntry {
  uint64_t seq = 0;
  double stamp_s = 0.0;
  ByteArena::Ref counts = 0;
  uint32_t robot = 0;
  // The combined fingerprint whose newest inquiry this is (S_single scores those), or kNoId.
  uint32_t newest_of_combined = kNoId;
};

struct OdometryEntry {
  uint64_t seq = 0;
  double stamp_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  uint32_t robot = 0;
};

// oldest_seq is not stored: it is the seq of the window's first inquiry.
struct CombinedEntry {
  uint64_t newest_seq = 0;
  double path_length_m = 0.0;
  double term_self_score = 0.0;
  // Per antenna sums, then the window's inquiry ids (gaps), all varint-encoded.
  ByteArena::Ref data = 0;
  uint32_t robot = 0;
  uint32_t n = 0;
  uint32_t newest_inquiry = kNoId;
};

// Bytes held per structure (capacities, i.e. what the allocator was asked for).
struct TableMemory {
  size_t inquiry_entries = 0;    // InquiryEntry + squared norms
  size_t inquiry_counts = 0;     // arena
  size_t inquiry_postings = 0;   // inverted index over raw inquiries
  size_t combined_entries = 0;   // CombinedEntry + squared norms
  size_t combined_data = 0;      // arena: sums and window ids
  size_t combined_postings = 0;  // inverted index over combined sums
  size_t odometry = 0;
  size_t per_robot = 0;  // seq-ordered id lists and seq sets
  size_t tags = 0;
  size_t total() const {
    return inquiry_entries + inquiry_counts + inquiry_postings + combined_entries + combined_data +
           combined_postings + odometry + per_robot + tags;
  }
};

// The in-memory content of the database: robots, tag dictionary, inquiries, odometry and combined
// fingerprints of every robot, with seq-ordered per-robot views and the two inverted indexes
// (raw inquiries, combined sums). Append-only. No locking and no validation beyond assertions:
// FingerprintStore validates before it logs and applies; recovery validates what it decodes.
class FingerprintTables {
 public:
  // --- Robots ---
  size_t num_robots() const { return robots_.size(); }
  std::optional<uint32_t> FindRobot(std::string_view id) const;
  // Requires !FindRobot(id).
  uint32_t AddRobot(std::string_view id);
  const std::string& robot_id(uint32_t robot) const { return robots_[robot].id; }
  // Position of the robot's id in ascending order of all ids: ties between equal similarities
  // break on (robot id, seq), which does not depend on registration order.
  uint32_t robot_rank(uint32_t robot) const { return robots_[robot].rank; }

  // --- Tags ---
  slam::TagDictionary& tags() { return tags_; }
  const slam::TagDictionary& tags() const { return tags_; }

  // Antennas of every stored fingerprint; 0 until the first is stored.
  size_t num_antennas() const { return num_antennas_; }

  // --- Bulk loading (recovery) ---
  // Between these calls, adding skips the per-robot seq sets and the inverted indexes, and
  // FinishBulkLoad builds them in one pass each: seq sets from sorted seqs (a snapshot lists all
  // inquiries before all odometry, which would leave a gap per message in between) and posting
  // lists at their exact size (no growth copies). Requires empty tables.
  void BeginBulkLoad();
  // InvalidArgument if a robot has an inquiry and an odometry sample with the same seq.
  [[nodiscard]] Status FinishBulkLoad();
  // During a bulk load, when a snapshot brings its posting lists: entries added until
  // EndSnapshotPostings are not indexed again, and LoadPostings installs their lists
  // (index 0: raw inquiries, 1: combined fingerprints).
  void BeginSnapshotPostings() { snapshot_postings_ = true; }
  // `continued`: the bytes are the next piece of a list split over several snapshot chunks.
  // Every list is checked (ValidPostingList) before it is installed.
  [[nodiscard]] Status LoadPostings(uint32_t index, size_t antenna, slam::TagIndex tag,
                                    std::string_view bytes, uint32_t postings, uint32_t last_doc,
                                    bool continued = false);
  void EndSnapshotPostings();

  // --- Robot messages (inquiries and odometry share one seq space per robot) ---
  bool HasMessage(uint32_t robot, uint64_t seq) const {
    return bulk_ ? BulkHasMessage(robot, seq) : robots_[robot].messages.Contains(seq);
  }
  const SeqSet& messages(uint32_t robot) const { return robots_[robot].messages; }
  // Require !HasMessage(robot, seq), seq >= 1, canonical counts and the table's antenna count.
  uint32_t AddInquiry(uint32_t robot, uint64_t seq, double stamp_s, const slam::Fingerprint& fp);
  uint32_t AddOdometry(uint32_t robot, uint64_t seq, double stamp_s, const slam::Pose2& pose);
  std::optional<uint32_t> FindInquiry(uint32_t robot, uint64_t seq) const;

  // --- Combined fingerprints, keyed by (robot, newest_seq) ---
  std::optional<uint32_t> FindCombined(uint32_t robot, uint64_t newest_seq) const;
  // `window` holds the ids of the window's inquiries, oldest first; its last one must be the
  // inquiry with seq newest_seq. Requires !FindCombined(robot, c.newest_seq).
  uint32_t AddCombined(uint32_t robot, const slam::CombinedFingerprint& c,
                       std::span<const uint32_t> window);

  // --- Reading ---
  size_t num_inquiries() const { return inquiries_.size(); }
  size_t num_odometry() const { return odometry_.size(); }
  size_t num_combined() const { return combined_.size(); }
  const InquiryEntry& inquiry(uint32_t id) const { return inquiries_[id]; }
  const OdometryEntry& odometry(uint32_t id) const { return odometry_[id]; }
  const CombinedEntry& combined(uint32_t id) const { return combined_[id]; }
  // Squared norm of one antenna's counts, exactly slam::SquaredNorm of them.
  double inquiry_squared_norm(uint32_t id, size_t antenna) const;
  double combined_squared_norm(uint32_t id, size_t antenna) const;
  // Σ of one antenna's sums (CombinedAntenna::total).
  uint64_t combined_total(uint32_t id, size_t antenna) const;
  // The largest Σ of counts of any stored inquiry on `antenna`: bounds eq. 9 for S_term pruning.
  uint64_t max_inquiry_total(size_t antenna) const {
    return antenna < max_inquiry_total_.size() ? max_inquiry_total_[antenna] : 0;
  }
  // The largest squared norm of any stored inquiry's counts on `antenna` (Cauchy-Schwarz bound).
  double max_inquiry_squared_norm(size_t antenna) const {
    return antenna < max_inquiry_norm_.size() ? max_inquiry_norm_[antenna] : 0.0;
  }
  // Adds Σ_k counts^(k) · weights[tag^(k)] over one antenna of a stored fingerprint, straight
  // from the arena. Used to score candidates exactly against a dense query.
  // The same for every antenna at once: dots[a] for a < num_antennas().
  void InquiryDots(uint32_t id, const std::vector<std::vector<uint32_t>>& weights,
                   uint64_t* dots) const;
  void CombinedDots(uint32_t id, const std::vector<std::vector<uint32_t>>& weights,
                    uint64_t* dots) const;
  // Decode into `out`, reusing its storage.
  void DecodeInquiry(uint32_t id, slam::Fingerprint& out) const;
  void DecodeCombined(uint32_t id, slam::CombinedFingerprint& out) const;
  void DecodeWindow(uint32_t id, std::vector<uint32_t>& inquiry_ids) const;
  // Calls fn(antenna, tag) for each tag inquiry `id` saw, straight from the arena (no decoding
  // into vectors); stops and returns false as soon as fn does.
  template <typename Fn>
  bool ForEachInquiryTag(uint32_t id, Fn&& fn) const {
    const uint8_t* p = inquiry_arena_.At(inquiries_[id].counts);
    for (size_t a = 0; a < num_antennas_; ++a) {
      const auto n = static_cast<size_t>(ReadVarint(p));
      slam::TagIndex tag = 0;
      for (size_t i = 0; i < n; ++i) {
        tag += static_cast<slam::TagIndex>(ReadVarint(p));
        ReadVarint(p);  // The count.
        if (!fn(a, tag)) return false;
      }
    }
    return true;
  }
  // Ids of one robot's entries in increasing seq order.
  std::span<const uint32_t> inquiries_of(uint32_t robot) const { return robots_[robot].inquiries; }
  std::span<const uint32_t> odometry_of(uint32_t robot) const { return robots_[robot].odometry; }
  std::span<const uint32_t> combined_of(uint32_t robot) const { return robots_[robot].combined; }

  const InvertedIndex& inquiry_index() const { return inquiry_index_; }
  const InvertedIndex& combined_index() const { return combined_index_; }

  TableMemory Memory() const;
  // Releases growth slack of vectors and posting lists (after a bulk load).
  void ShrinkToFit();

 private:
  struct Robot {
    std::string id;
    uint32_t rank = 0;
    SeqSet messages;
    std::vector<uint32_t> inquiries;  // ids sorted by seq
    std::vector<uint32_t> odometry;
    std::vector<uint32_t> combined;  // sorted by newest_seq
  };

  void SetAntennas(size_t num_antennas);
  bool BulkHasMessage(uint32_t robot, uint64_t seq) const;
  std::optional<uint32_t> FindOdometry(uint32_t robot, uint64_t seq) const;

  std::vector<Robot> robots_;
  std::unordered_map<std::string, uint32_t> robot_by_id_;
  slam::TagDictionary tags_;
  size_t num_antennas_ = 0;
  bool bulk_ = false;
  bool snapshot_postings_ = false;
  // Entries below these ids are already in the indexes (from a snapshot's posting lists).
  uint32_t indexed_inquiries_ = 0;
  uint32_t indexed_combined_ = 0;

  // Squared norms are sums of squared integer counts: they fit a uint32 except in absurd cases,
  // which store kNormTooLarge and are recomputed from the counts when asked for.
  static constexpr uint32_t kNormTooLarge = 0xFFFFFFFFu;
  static uint32_t CompactNorm(double squared_norm);

  std::vector<InquiryEntry> inquiries_;
  std::vector<uint32_t> inquiry_norms_;
  ByteArena inquiry_arena_;
  std::vector<OdometryEntry> odometry_;
  std::vector<CombinedEntry> combined_;
  std::vector<uint32_t> combined_norms_;
  std::vector<uint32_t> combined_totals_;    // Compact like the norms.
  std::vector<uint64_t> max_inquiry_total_;  // Per antenna.
  std::vector<double> max_inquiry_norm_;     // Per antenna, squared.
  ByteArena combined_arena_;
  InvertedIndex inquiry_index_;
  InvertedIndex combined_index_;
  std::vector<uint8_t> scratch_;
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_FINGERPRINT_TABLES_H_
