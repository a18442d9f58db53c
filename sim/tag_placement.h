#ifndef TAGFLEET_SIM_TAG_PLACEMENT_H_
#define TAGFLEET_SIM_TAG_PLACEMENT_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/layout.h"
#include "sim/multipath_field.h"
#include "sim/random_streams.h"
#include "slam/core/epc.h"

namespace tagfleet::sim {

// A passive UHF tag as the radio model sees it.
struct SimTag {
  slam::Epc epc;
  Eigen::Vector3d position_m;
  // Unit horizontal normal of the product surface the tag is stuck on; waves arriving from behind
  // pass through the product first.
  Eigen::Vector3d facing;
  // Unit axis of the tag's dipole antenna (in the surface plane): no energy is received along it.
  Eigen::Vector3d dipole_axis;
  // Detuning and absorption by the product the tag is attached to (liquids, metal foil).
  double mounting_loss_db = 0.0;
  MultipathField multipath;
  size_t face = 0;  // index into Layout::faces of the face it is stuck on
};

struct TagPlacementSpec {
  int count = 0;
  // Heights: uniform in [z_min_m, z_max_m], or, if z_levels_m is set, one of the levels (shelf
  // or pallet level) plus uniform jitter of +-z_level_jitter_m.
  double z_min_m = 0.1;
  double z_max_m = 1.8;
  std::vector<double> z_levels_m;
  double z_level_jitter_m = 0.2;
  // Distance of the tag in front of the face (packaging sticks out of the shelf edge).
  double face_offset_m = 0.02;
  // Keep tags this far from the ends of a face.
  double face_end_margin_m = 0.1;
  // Dipole orientation mix in the surface plane: horizontal, vertical, otherwise any angle.
  double horizontal_fraction = 0.4;
  double vertical_fraction = 0.4;
  double orientation_jitter_rad = 0.17;
  // Tags on the side of a product: the surface is turned 30..90 degrees about the vertical.
  double side_facing_fraction = 0.2;
  // Product detuning, normal, clipped at 0 dB.
  double mounting_loss_mean_db = 3.0;
  double mounting_loss_stddev_db = 2.0;
  MultipathSpec multipath;
};

// Places spec.count tags on the layout's faces, uniformly by face length. Tag i gets
// MakeEpc(epc_scenario_code, i).
std::vector<SimTag> PlaceTags(const Layout& layout, const TagPlacementSpec& spec,
                              uint8_t epc_scenario_code, Rng& rng);

// A face of the layout drawn uniformly by length, leaving out the faces of obstacle
// `exclude_obstacle` (-1: none; if that leaves no face, any face). The draw PlaceTags makes.
size_t DrawFaceByLength(const Layout& layout, int exclude_obstacle, Rng& rng);

// One tag on layout.faces[face], placed as PlaceTags places each of its tags (position along the
// face, height, facing, dipole orientation, product loss, multipath).
SimTag PlaceTagOnFace(const Layout& layout, size_t face, const TagPlacementSpec& spec,
                      const slam::Epc& epc, Rng& rng);

// A deterministic SGTIN-like EPC: fixed header and company prefix, one byte naming the scenario,
// then the serial number. Distinct (code, serial) give distinct EPCs for serial < 2^56.
slam::Epc MakeEpc(uint8_t scenario_code, uint64_t serial);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_TAG_PLACEMENT_H_
