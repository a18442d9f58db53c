#include "transport/dds_entity.h"

#include <dds/dds.h>

#include <type_traits>

namespace tagfleet::transport {

static_assert(std::is_same_v<dds_entity_t, EntityHandle>);

void DdsEntity::Delete(EntityHandle handle) noexcept { (void)dds_delete(handle); }

}  // namespace tagfleet::transport
