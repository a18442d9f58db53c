#include "tools/inventory_change_flags.h"

namespace tagfleet::tools {

void AddInventoryChangeFlags(CLI::App& app, sim::InventoryChangeOptions* o) {
  app.add_option("--moves-per-hour", o->moves_per_hour,
                 "Inventory changes: share of the tags present that move to a free place on "
                 "another shelf, per hour of simulated time (ground truth in tag_changes.csv)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--removals-per-hour", o->removals_per_hour,
                 "Inventory changes: share of the tags present that disappear, per hour")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--additions-per-hour", o->additions_per_hour,
                 "Inventory changes: new tags placed on shelves per hour, as a share of the "
                 "initial tag count (new EPCs, listed in tag_changes.csv only)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--change-horizon-h", o->horizon_h,
                 "Inventory changes happen in the first this many hours of simulated time, "
                 "whatever the robots' number and lengths; the inventory stays as it is after")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
}

}  // namespace tagfleet::tools
