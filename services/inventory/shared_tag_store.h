#ifndef TAGFLEET_SERVICES_INVENTORY_SHARED_TAG_STORE_H_
#define TAGFLEET_SERVICES_INVENTORY_SHARED_TAG_STORE_H_

#include <pthread.h>

#include <atomic>
#include <mutex>
#include <shared_mutex>
#include <utility>

#include "services/inventory/tag_store.h"

namespace tagfleet::inventory {

// A reader-writer lock that lets a waiting writer go first. glibc's default (and so
// std::shared_mutex) prefers readers: HTTP handlers reading without pause could then hold off
// the DDS loop's writes indefinitely. With writer preference the loop waits at most for the
// reads already in progress.
class WriterFirstLock {
 public:
  WriterFirstLock();
  ~WriterFirstLock();
  WriterFirstLock(const WriterFirstLock&) = delete;
  WriterFirstLock& operator=(const WriterFirstLock&) = delete;

  void lock();
  void unlock();
  void lock_shared();
  void unlock_shared();

 private:
  pthread_rwlock_t lock_;
};

// One replica's tag map, written by its DDS loop (the one writer) and read by HTTP handlers on
// their own threads. The writer reads without a lock (nobody else writes); every other thread
// reads through Read, under the shared lock.
class SharedTagStore {
 public:
  explicit SharedTagStore(double cell_size_m = 2.0) : store_(cell_size_m) {}

  // Writer thread only.
  const TagStore& writer_view() const { return store_; }
  // f(TagStore&) under the exclusive lock; writer thread only.
  template <typename F>
  decltype(auto) Write(F&& f) {
    std::unique_lock lock(lock_);
    return std::forward<F>(f)(store_);
  }
  // Marks the map complete (MapReadiness said so); readers answer from then on. Latched.
  void SetReady() { ready_.store(true, std::memory_order_release); }

  // Any thread.
  bool ready() const { return ready_.load(std::memory_order_acquire); }
  // f(const TagStore&) under the shared lock. Keep f short: a waiting write waits for it.
  template <typename F>
  decltype(auto) Read(F&& f) const {
    std::shared_lock lock(lock_);
    return std::forward<F>(f)(static_cast<const TagStore&>(store_));
  }

 private:
  mutable WriterFirstLock lock_;
  TagStore store_;
  std::atomic<bool> ready_{false};
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_SHARED_TAG_STORE_H_
