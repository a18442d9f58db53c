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
    ++list.postings;
  }
  return counts.size();
}

void InvertedIndex::CountAntenna(uint32_t doc, size_t antenna, const slam::SparseCounts& counts) {
  for (const slam::TagCount& c : counts) {
    PostingList& list = List(antenna, c.tag);
    // Every counted posting adds at least two bytes: none counted yet means "after last_doc".
    const uint32_t prev = list.counted_bytes == 0 ? list.last_doc : list.counted_last_doc;
    list.counted_bytes += static_cast<uint32_t>(VarintSize(doc - prev) + VarintSize(c.count));
    list.counted_last_doc = doc;
  }
}

void InvertedIndex::ReserveCounted() {
  for (auto& lists : lists_) {
    for (PostingList& l : lists) {
      // The slack of 10 bytes lets the next live append proceed without an immediate copy.
      if (l.counted_bytes > 0) l.Reserve(l.size + l.counted_bytes + 10);
      l.counted_bytes = 0;
    }
  }
}

std::vector<std::vector<InvertedIndex::ListCut>> InvertedIndex::Cut() const {
  std::vector<std::vector<ListCut>> cut(lists_.size());
  for (size_t a = 0; a < lists_.size(); ++a) {
    cut[a].resize(lists_[a].size());
    for (size_t t = 0; t < lists_[a].size(); ++t) {
      const PostingList& l = lists_[a][t];
      cut[a][t] = {l.size, l.postings, l.last_doc};
    }
  }
  return cut;
}

std::string_view InvertedIndex::ListBytes(size_t antenna, slam::TagIndex tag,
                                          uint32_t bytes) const {
  const PostingList& l = lists_[antenna][tag];
  assert(bytes <= l.size);
  return {reinterpret_cast<const char*>(l.data.get()), bytes};
}

void InvertedIndex::LoadList(size_t antenna, slam::TagIndex tag, std::string_view bytes,
                             uint32_t postings, uint32_t last_doc) {
  PostingList& list = List(antenna, tag);
  assert(list.size == 0);
  list.Reserve(static_cast<uint32_t>(bytes.size()) + 10);
  if (!bytes.empty()) std::memcpy(list.data.get(), bytes.data(), bytes.size());
  list.size = static_cast<uint32_t>(bytes.size());
  list.postings = postings;
  list.last_doc = last_doc;
  num_postings_ += postings;
}

void InvertedIndex::AppendListPiece(size_t antenna, slam::TagIndex tag, std::string_view bytes,
                                    uint32_t postings, uint32_t last_doc) {
  PostingList& list = List(antenna, tag);
  assert(list.size > 0);
  // Pieces arrive one after another: grow geometrically, ShrinkToFit after the load trims.
  const uint64_t need = uint64_t{list.size} + bytes.size() + 10;
  if (need > list.capacity) {
    list.Reserve(static_cast<uint32_t>(
        std::min<uint64_t>(UINT32_MAX, std::max<uint64_t>(need, uint64_t{list.capacity} * 3 / 2))));
  }
  std::memcpy(list.data.get() + list.size, bytes.data(), bytes.size());
  list.size += static_cast<uint32_t>(bytes.size());
  list.postings += postings;
  list.last_doc = last_doc;
  num_postings_ += postings;
}

InvertedIndex::ListCut InvertedIndex::ListState(size_t antenna, slam::TagIndex tag) const {
  if (antenna >= lists_.size() || tag >= lists_[antenna].size()) return {};
  const PostingList& l = lists_[antenna][tag];
  return {l.size, l.postings, l.last_doc};
}

bool ValidPostingList(std::string_view bytes, uint32_t postings, uint32_t last_doc, bool fresh,
                      uint32_t after_doc, size_t docs) {
  const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
  const uint8_t* end = p + bytes.size();
  uint64_t doc = after_doc;
  for (uint32_t i = 0; i < postings; ++i) {
    uint32_t gap = 0;
    uint32_t count = 0;
    if (!ReadVarint32Bounded(p, end, &gap) || !ReadVarint32Bounded(p, end, &count)) return false;
    if (count == 0 || (gap == 0 && !(fresh && i == 0))) return false;
    doc += gap;
    if (doc >= docs) return false;
  }
  return p == end && (postings == 0 || doc == last_doc);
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
