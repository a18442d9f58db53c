#ifndef TAGFLEET_SERVICES_INVENTORY_OPENAPI_DOCUMENT_H_
#define TAGFLEET_SERVICES_INVENTORY_OPENAPI_DOCUMENT_H_

#include <string_view>

namespace tagfleet::inventory {

// services/inventory/openapi.json as it was when the binary was built (embedded by CMake), so
// that the document served at /openapi.json is the checked-in file.
std::string_view OpenApiDocument();

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_OPENAPI_DOCUMENT_H_
