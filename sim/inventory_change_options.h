#ifndef TAGFLEET_SIM_INVENTORY_CHANGE_OPTIONS_H_
#define TAGFLEET_SIM_INVENTORY_CHANGE_OPTIONS_H_

namespace tagfleet::sim {

// How the inventory changes while the robots drive (docs/simulator.md, "Inventory changes").
// Rates are per hour of simulated time; with all three 0 (the default) the tags stay where they
// were placed and the simulator's output is what it was before changes existed.
struct InventoryChangeOptions {
  // Share of the tags present at the start of each hour that move to another shelf in it.
  double moves_per_hour = 0.0;
  // Share of the tags present at the start of each hour that disappear in it.
  double removals_per_hour = 0.0;
  // New tags per hour, as a share of the initial tag count.
  double additions_per_hour = 0.0;
  // Changes happen in [0, horizon_h) hours of simulated time, whatever the robots do, so that a
  // robot's data do not depend on how many robots are simulated; after it the inventory stays.
  // 8 h covers a shift (and the default run lengths several times over).
  int horizon_h = 8;

  bool any() const {
    return moves_per_hour > 0.0 || removals_per_hour > 0.0 || additions_per_hour > 0.0;
  }
};

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_INVENTORY_CHANGE_OPTIONS_H_
