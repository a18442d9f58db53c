#include "fingerprint_db/inverted_index.h"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace tagfleet::db {

void InvertedIndex::PostingList::Reserve(uint32_t bytes) {
  if (bytes <= capacity) return;
  auto grown = std::make_unique<uint8_t[]>(bytes);
  if (size > 0) std::memcpy(grown.get(), data.get(), size);
  data = std::move(grown);
  capacity = bytes;
}

InvertedIndex::PostingList& InvertedIndex::List(size_t antenna, slam::TagIndex tag) {
  if (lists_.size() <= antenna) lists_.resize(antenna + 1);
  std::vector<PostingList>& lists = lists_[antenna];
  if (tag >= lists.size()) lists.resize(static_cast<size_t>(tag) + 1 + tag / 8);
  return lists[tag];
}

void InvertedIndex::AddAntenna(uint32_t doc, size_t antenna, const slam::SparseCounts& counts) {
  num_postings_ += AddAntennaBulk(doc, antenna, counts);
}

size_t InvertedIndex::AddAntennaBulk(uint32_t doc, size_t antenna,
                                     const slam::SparseCounts& counts) {
  for (const slam::TagCount& c : counts) {
    PostingList& list = List(antenna, c.tag);
    // The first posting's gap is the id itself (last_doc starts at 0).
    assert(list.size == 0 || doc > list.last_doc);
    if (list.capacity - list.size < 10) {  // Two varints of at most 5 bytes.
      // A quarter more, not double: slack is memory per stored inquiry (gentle_growth.h).
      list.Reserve(list.size + std::max<uint32_t>(16, list.size / 4));
    }
    uint8_t* p = list.data.get() + list.size;
    const size_t n = EncodeVarint(doc - list.last_doc, p);
    list.size += static_cast<uint32_t>(n + EncodeVarint(c.count, p + n));
    list.last_doc = doc;
  }
  return counts.size();
}

void InvertedIndex::CountAntenna(uint32_t doc, size_t antenna, const slam::SparseCounts& counts) {
  for (const slam::TagCount& c : counts) {
    PostingList& list = List(antenna, c.tag);
    list.counted_bytes +=
        static_cast<uint32_t>(VarintSize(doc - list.last_doc) + VarintSize(c.count));
    list.last_doc = doc;
  }
}

void InvertedIndex::ReserveCounted() {
  assert(num_postings_ == 0);
  for (auto& lists : lists_) {
    for (PostingList& l : lists) {
      // The slack of 10 bytes lets the next live append proceed without an immediate copy.
      if (l.counted_bytes > 0) l.Reserve(l.counted_bytes + 10);
      l.counted_bytes = 0;
      l.last_doc = 0;
    }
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
    for (const PostingList& l : lists) bytes += l.capacity;
  }
  return bytes;
}

void InvertedIndex::ShrinkToFit() {
  for (auto& lists : lists_) {
    for (PostingList& l : lists) {
      if (l.capacity > l.size + 10) {
        auto exact = std::make_unique<uint8_t[]>(l.size + 10);
        if (l.size > 0) std::memcpy(exact.get(), l.data.get(), l.size);
        l.data = std::move(exact);
        l.capacity = l.size + 10;
      }
    }
  }
}

}  // namespace tagfleet::db
