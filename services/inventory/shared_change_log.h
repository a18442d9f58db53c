#ifndef TAGFLEET_SERVICES_INVENTORY_SHARED_CHANGE_LOG_H_
#define TAGFLEET_SERVICES_INVENTORY_SHARED_CHANGE_LOG_H_

#include <atomic>
#include <cstddef>
#include <mutex>
#include <shared_mutex>
#include <utility>

#include "services/inventory/change_log.h"
#include "services/inventory/shared_tag_store.h"

namespace tagfleet::inventory {

// One replica's change log, written by its DDS loop and read by HTTP handlers: the arrangement
// of SharedTagStore (one writer that reads without a lock, readers under the shared side of a
// writer-first lock).
class SharedChangeLog {
 public:
  explicit SharedChangeLog(size_t max_changes = 100000) : log_(max_changes) {}

  // Writer thread only.
  const ChangeLog& writer_view() const { return log_; }
  template <typename F>
  decltype(auto) Write(F&& f) {
    std::unique_lock lock(lock_);
    return std::forward<F>(f)(log_);
  }
  // Whether the change history is still arriving (see InventoryService: a replica that has
  // received changes answers changes queries once that stream has settled).
  void SetSettling(bool settling) { settling_.store(settling, std::memory_order_release); }

  // Any thread.
  bool settling() const { return settling_.load(std::memory_order_acquire); }
  template <typename F>
  decltype(auto) Read(F&& f) const {
    std::shared_lock lock(lock_);
    return std::forward<F>(f)(static_cast<const ChangeLog&>(log_));
  }

 private:
  mutable WriterFirstLock lock_;
  ChangeLog log_;
  std::atomic<bool> settling_{false};
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_SHARED_CHANGE_LOG_H_
