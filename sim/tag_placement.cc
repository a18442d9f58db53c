#include "sim/tag_placement.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

namespace tagfleet::sim {

slam::Epc MakeEpc(uint8_t scenario_code, uint64_t serial) {
  char text[32];
  std::snprintf(text, sizeof(text), "30F4257B%02X%014llX", static_cast<unsigned>(scenario_code),
                static_cast<unsigned long long>(serial & 0x00FFFFFFFFFFFFFFull));
  const auto epc = slam::Epc::Parse(text);
  assert(epc.has_value());
  return *epc;
}

size_t DrawFaceByLength(const Layout& layout, int exclude_obstacle, Rng& rng) {
  const auto eligible = [&](const ShelfFace& f) {
    return exclude_obstacle < 0 || f.obstacle != exclude_obstacle;
  };
  bool any = false;
  for (const ShelfFace& f : layout.faces) any = any || eligible(f);
  if (!any) exclude_obstacle = -1;
  double total = 0.0;
  for (const ShelfFace& f : layout.faces) {
    if (eligible(f)) total += f.length_m();
  }
  const double u = Uniform(rng, 0.0, total);
  // The first face whose cumulative length exceeds u (upper bound), the last if rounding
  // leaves none.
  double cumulative = 0.0;
  size_t last = 0;
  for (size_t i = 0; i < layout.faces.size(); ++i) {
    if (!eligible(layout.faces[i])) continue;
    cumulative += layout.faces[i].length_m();
    if (cumulative > u) return i;
    last = i;
  }
  return last;
}

SimTag PlaceTagOnFace(const Layout& layout, size_t face_index, const TagPlacementSpec& spec,
                      const slam::Epc& epc, Rng& rng) {
  const ShelfFace& face = layout.faces[face_index];
  const double len = face.length_m();
  const double margin = std::min(spec.face_end_margin_m, 0.25 * len);
  const double along = Uniform(rng, margin, len - margin);
  const Eigen::Vector2d dir = (face.b_m - face.a_m) / len;
  const Eigen::Vector2d xy = face.a_m + along * dir + spec.face_offset_m * face.outward_normal;

  double z;
  if (!spec.z_levels_m.empty()) {
    z = spec.z_levels_m[UniformIndex(rng, spec.z_levels_m.size())] +
        Uniform(rng, -spec.z_level_jitter_m, spec.z_level_jitter_m);
  } else {
    z = Uniform(rng, spec.z_min_m, spec.z_max_m);
  }

  SimTag tag;
  tag.epc = epc;
  tag.face = face_index;
  tag.position_m = {xy.x(), xy.y(), std::max(0.02, z)};

  double facing_angle = std::atan2(face.outward_normal.y(), face.outward_normal.x());
  if (Bernoulli(rng, spec.side_facing_fraction)) {
    const double turn = Uniform(rng, M_PI / 6.0, M_PI / 2.0);
    facing_angle += Bernoulli(rng, 0.5) ? turn : -turn;
  }
  tag.facing = {std::cos(facing_angle), std::sin(facing_angle), 0.0};

  // Basis of the surface plane: horizontal h and vertical v.
  const Eigen::Vector3d h(-tag.facing.y(), tag.facing.x(), 0.0);
  const Eigen::Vector3d v(0.0, 0.0, 1.0);
  const double kind = Uniform01(rng);
  double xi;
  if (kind < spec.horizontal_fraction) {
    xi = Normal(rng, 0.0, spec.orientation_jitter_rad);
  } else if (kind < spec.horizontal_fraction + spec.vertical_fraction) {
    xi = Normal(rng, M_PI / 2.0, spec.orientation_jitter_rad);
  } else {
    xi = Uniform(rng, 0.0, M_PI);
  }
  tag.dipole_axis = std::cos(xi) * h + std::sin(xi) * v;
  tag.mounting_loss_db =
      std::max(0.0, Normal(rng, spec.mounting_loss_mean_db, spec.mounting_loss_stddev_db));
  tag.multipath = MultipathField::Random(spec.multipath, rng);
  return tag;
}

std::vector<SimTag> PlaceTags(const Layout& layout, const TagPlacementSpec& spec,
                              uint8_t epc_scenario_code, Rng& rng) {
  std::vector<SimTag> tags;
  if (spec.count <= 0 || layout.faces.empty()) return tags;
  tags.reserve(static_cast<size_t>(spec.count));
  for (int i = 0; i < spec.count; ++i) {
    const size_t face = DrawFaceByLength(layout, -1, rng);
    tags.push_back(PlaceTagOnFace(layout, face, spec,
                                  MakeEpc(epc_scenario_code, static_cast<uint64_t>(i)), rng));
  }
  return tags;
}

}  // namespace tagfleet::sim
