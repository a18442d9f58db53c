#include "fingerprint_db/inverted_index.h"

#include <cassert>

namespace tagfleet::db {

void InvertedIndex::AddAntenna(uint32_t doc, size_t antenna, const slam::SparseCounts& counts) {
  if (lists_.size() <= antenna) lists_.resize(antenna + 1);
  std::vector<PostingList>& lists = lists_[antenna];
  for (const slam::TagCount& c : counts) {
    if (c.tag >= lists.size()) lists.resize(static_cast<size_t>(c.tag) + 1);
    PostingList& list = lists[c.tag];
    // The first posting's gap is the id itself (last_doc starts at 0).
    assert(list.bytes.empty() || doc > list.last_doc);
    AppendVarint(doc - list.last_doc, list.bytes);
    AppendVarint(c.count, list.bytes);
    list.last_doc = doc;
    ++num_postings_;
  }
}

size_t InvertedIndex::PostingCount(size_t antenna, slam::TagIndex tag) const {
  size_t n = 0;
  ForEachPosting(antenna, tag, [&n](uint32_t, uint32_t) { ++n; });
  return n;
}

size_t InvertedIndex::MemoryBytes() const {
  size_t bytes = lists_.capacity() * sizeof(lists_[0]);
  for (const auto& lists : lists_) {
    bytes += lists.capacity() * sizeof(PostingList);
    for (const PostingList& l : lists) bytes += l.bytes.capacity();
  }
  return bytes;
}

void InvertedIndex::ShrinkToFit() {
  for (auto& lists : lists_)
    for (PostingList& l : lists) l.bytes.shrink_to_fit();
}

}  // namespace tagfleet::db
