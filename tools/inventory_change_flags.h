#ifndef TAGFLEET_TOOLS_INVENTORY_CHANGE_FLAGS_H_
#define TAGFLEET_TOOLS_INVENTORY_CHANGE_FLAGS_H_

#include <CLI/CLI.hpp>

#include "sim/inventory_change_options.h"

namespace tagfleet::tools {

// --moves-per-hour, --removals-per-hour, --additions-per-hour and --change-horizon-h, writing
// into *options (which must outlive parsing): the one definition of these flags for every
// command that simulates (docs/simulator.md, "Inventory changes").
void AddInventoryChangeFlags(CLI::App& app, sim::InventoryChangeOptions* options);

}  // namespace tagfleet::tools

#endif  // TAGFLEET_TOOLS_INVENTORY_CHANGE_FLAGS_H_
