#ifndef TAGFLEET_TRANSPORT_DDS_ENTITY_H_
#define TAGFLEET_TRANSPORT_DDS_ENTITY_H_

#include <string_view>
#include <utility>

#include "common/status.h"
#include "transport/dds_error.h"
#include "transport/entity_handle.h"

namespace tagfleet::transport {

// Sole owner of one Cyclone entity (participant, topic, reader, writer, waitset, condition).
// Deleting an entity deletes its children, so an owner of a child must be destroyed before the
// owner of its parent; declaring members in creation order gives exactly that. Deleting a child
// whose parent is already gone only returns an error code, which the destructor ignores.
class DdsEntity {
 public:
  DdsEntity() = default;
  explicit DdsEntity(EntityHandle handle) : handle_(handle > 0 ? handle : 0) {}
  ~DdsEntity() { Reset(); }

  DdsEntity(DdsEntity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  DdsEntity& operator=(DdsEntity&& other) noexcept {
    if (this != &other) {
      Reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  DdsEntity(const DdsEntity&) = delete;
  DdsEntity& operator=(const DdsEntity&) = delete;

  // Wraps the result of a dds_create_* call; a negative result is the error it reports.
  [[nodiscard]] static StatusOr<DdsEntity> FromCreate(EntityHandle rc, std::string_view what) {
    if (rc < 0) return DdsError(rc, what);
    return DdsEntity(rc);
  }

  EntityHandle get() const { return handle_; }
  bool valid() const { return handle_ > 0; }

  void Reset() noexcept {
    if (handle_ > 0) Delete(handle_);
    handle_ = 0;
  }
  // Gives up ownership.
  EntityHandle Release() noexcept { return std::exchange(handle_, 0); }

 private:
  static void Delete(EntityHandle handle) noexcept;  // dds_delete, errors ignored

  EntityHandle handle_ = 0;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_DDS_ENTITY_H_
