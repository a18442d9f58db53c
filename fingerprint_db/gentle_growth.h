#ifndef TAGFLEET_FINGERPRINT_DB_GENTLE_GROWTH_H_
#define TAGFLEET_FINGERPRINT_DB_GENTLE_GROWTH_H_

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tagfleet::db {

// Makes room for `extra` more elements, growing by a quarter instead of the library's doubling.
// The tables grow all shift long and are never trimmed while open, so growth slack is memory
// wasted per stored inquiry (up to half with doubling, an eighth on average with this); the price
// is a few more copies, amortised O(1) still.
template <typename T>
void ReserveGently(std::vector<T>& v, size_t extra = 1) {
  if (v.capacity() - v.size() >= extra) return;
  v.reserve(v.size() + std::max(extra, v.size() / 4 + 8));
}

template <typename T>
void PushBackGently(std::vector<T>& v, T value) {
  ReserveGently(v);
  v.push_back(std::move(value));
}

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_GENTLE_GROWTH_H_
