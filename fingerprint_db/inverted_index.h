#ifndef TAGFLEET_FINGERPRINT_DB_INVERTED_INDEX_H_
#define TAGFLEET_FINGERPRINT_DB_INVERTED_INDEX_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "fingerprint_db/varint.h"
#include "slam/core/fingerprint.h"

namespace tagfleet::db {

// Postings per (antenna, tag): the documents (dense ids, added in increasing order) whose counts
// on that antenna include the tag, each with its count. A posting is two varints, the gap to the
// previous document id and the count, usually two bytes in all.
// Checks bytes from a file before they become (part of) a posting list: exactly `postings`
// well-formed postings, documents strictly increasing from `after_doc` (a fresh list, `fresh`,
// may start at document 0), every count >= 1, the last document `last_doc` and below `docs`.
bool ValidPostingList(std::string_view bytes, uint32_t postings, uint32_t last_doc, bool fresh,
                      uint32_t after_doc, size_t docs);

class InvertedIndex {
 public:
  // Adds document `doc` with per-antenna counts. Ids must increase from document to document.
  void Add(uint32_t doc, std::span<const slam::SparseCounts> antennas) {
    for (size_t a = 0; a < antennas.size(); ++a) AddAntenna(doc, a, antennas[a]);
  }
  void AddAntenna(uint32_t doc, size_t antenna, const slam::SparseCounts& counts);

  // Calls fn(doc, count) for every posting of (antenna, tag), in increasing doc order.
  template <typename Fn>
  void ForEachPosting(size_t antenna, slam::TagIndex tag, Fn&& fn) const {
    if (antenna >= lists_.size() || tag >= lists_[antenna].size()) return;
    const PostingList& list = lists_[antenna][tag];
    const uint8_t* p = list.data.get();
    const uint8_t* end = p + list.size;
    uint32_t doc = 0;
    while (p < end) {
      doc += static_cast<uint32_t>(ReadVarint(p));
      const auto count = static_cast<uint32_t>(ReadVarint(p));
      fn(doc, count);
    }
  }

  // Bulk building (recovery): Count every posting to be added first, then ReserveCounted, then
  // Add them all; the lists get exactly the capacity they need instead of growing by copies.
  void CountAntenna(uint32_t doc, size_t antenna, const slam::SparseCounts& counts);
  void ReserveCounted();

  // Snapshots store the lists as they are in memory. Cut() notes each list's length at one
  // instant (documents only ever get larger ids, so a list's first `bytes` then hold exactly the
  // postings of the documents stored by then); ListBytes reads such a prefix; LoadList installs
  // a list into an index that does not have it yet.
  struct ListCut {
    uint32_t bytes = 0;
    uint32_t postings = 0;
    uint32_t last_doc = 0;
  };
  std::vector<std::vector<ListCut>> Cut() const;
  std::string_view ListBytes(size_t antenna, slam::TagIndex tag, uint32_t bytes) const;
  void LoadList(size_t antenna, slam::TagIndex tag, std::string_view bytes, uint32_t postings,
                uint32_t last_doc);
  // Appends the next piece of a list split over several snapshot chunks; the piece's first gap
  // counts from the list's current last document.
  void AppendListPiece(size_t antenna, slam::TagIndex tag, std::string_view bytes,
                       uint32_t postings, uint32_t last_doc);
  // Postings (count, last document) of (antenna, tag) so far; zeros for a list never added to.
  ListCut ListState(size_t antenna, slam::TagIndex tag) const;
  // AddAntenna for bulk building: different antennas may be filled from different threads
  // concurrently (after ReserveCounted; nothing else may run meanwhile). Returns the postings
  // added; pass their total to AddBulkPostingCount when all threads are done.
  size_t AddAntennaBulk(uint32_t doc, size_t antenna, const slam::SparseCounts& counts);
  void AddBulkPostingCount(size_t postings) { num_postings_ += postings; }
  size_t num_antennas() const { return lists_.size(); }

  // Number of postings of (antenna, tag).
  size_t PostingCount(size_t antenna, slam::TagIndex tag) const;
  size_t num_postings() const { return num_postings_; }
  // Heap bytes held by the posting lists (capacity, not size).
  size_t MemoryBytes() const;
  // Releases growth slack, e.g. after a bulk load.
  void ShrinkToFit();

 private:
  // A growable byte buffer: postings are appended a few bytes at a time, which through
  // std::vector::insert costs a memmove call each.
  struct PostingList {
    std::unique_ptr<uint8_t[]> data;
    uint32_t size = 0;
    uint32_t capacity = 0;
    uint32_t last_doc = 0;
    uint32_t postings = 0;
    // Bulk building: bytes counted so far, and the doc of the last counted posting.
    uint32_t counted_bytes = 0;
    uint32_t counted_last_doc = 0;
    void Reserve(uint32_t bytes);
  };
  PostingList& List(size_t antenna, slam::TagIndex tag);
  std::vector<std::vector<PostingList>> lists_;  // [antenna][tag]
  size_t num_postings_ = 0;
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_INVERTED_INDEX_H_
