#include "services/inventory/shared_tag_store.h"

#include <cstdlib>

namespace tagfleet::inventory {

WriterFirstLock::WriterFirstLock() {
  pthread_rwlockattr_t attr;
  pthread_rwlockattr_init(&attr);
  pthread_rwlockattr_setkind_np(&attr, PTHREAD_RWLOCK_PREFER_WRITER_NONRECURSIVE_NP);
  if (pthread_rwlock_init(&lock_, &attr) != 0) std::abort();
  pthread_rwlockattr_destroy(&attr);
}

WriterFirstLock::~WriterFirstLock() { pthread_rwlock_destroy(&lock_); }

// Failures here are misuse (unlocking what is not held, locking twice): programmer errors.
void WriterFirstLock::lock() {
  if (pthread_rwlock_wrlock(&lock_) != 0) std::abort();
}
void WriterFirstLock::unlock() {
  if (pthread_rwlock_unlock(&lock_) != 0) std::abort();
}
void WriterFirstLock::lock_shared() {
  if (pthread_rwlock_rdlock(&lock_) != 0) std::abort();
}
void WriterFirstLock::unlock_shared() {
  if (pthread_rwlock_unlock(&lock_) != 0) std::abort();
}

}  // namespace tagfleet::inventory
