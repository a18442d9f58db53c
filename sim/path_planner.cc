#include "sim/path_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagfleet::sim {
namespace {

struct Loop {
  int c0, r0, c1, r1;
};

// Boundary nodes of the loop in counter-clockwise order (columns grow with x, rows with y).
std::vector<int> Perimeter(const WaypointGraph& g, const Loop& l) {
  std::vector<int> out;
  for (int c = l.c0; c < l.c1; ++c) out.push_back(g.Index(c, l.r0));
  for (int r = l.r0; r < l.r1; ++r) out.push_back(g.Index(l.c1, r));
  for (int c = l.c1; c > l.c0; --c) out.push_back(g.Index(c, l.r1));
  for (int r = l.r1; r > l.r0; --r) out.push_back(g.Index(l.c0, r));
  return out;
}

// Shortest distances over the grid graph from `source` and the predecessor of each node
// (Dijkstra; ties go to the lower node index, so the result is deterministic).
void ShortestPaths(const WaypointGraph& g, int source, std::vector<double>* dist,
                   std::vector<int>* prev) {
  const size_t n = g.size();
  dist->assign(n, std::numeric_limits<double>::infinity());
  prev->assign(n, -1);
  std::vector<bool> done(n, false);
  (*dist)[static_cast<size_t>(source)] = 0.0;
  for (size_t iter = 0; iter < n; ++iter) {
    int u = -1;
    for (size_t i = 0; i < n; ++i) {
      if (!done[i] && (u < 0 || (*dist)[i] < (*dist)[static_cast<size_t>(u)])) {
        u = static_cast<int>(i);
      }
    }
    if (u < 0 || std::isinf((*dist)[static_cast<size_t>(u)])) break;
    done[static_cast<size_t>(u)] = true;
    for (const int v : g.Neighbours(u)) {
      const double d =
          (*dist)[static_cast<size_t>(u)] +
          (g.nodes_m[static_cast<size_t>(u)] - g.nodes_m[static_cast<size_t>(v)]).norm();
      if (d < (*dist)[static_cast<size_t>(v)] - 1e-12) {
        (*dist)[static_cast<size_t>(v)] = d;
        (*prev)[static_cast<size_t>(v)] = u;
      }
    }
  }
}

double StopAt(const StopSpec& spec, Rng& rng) {
  return Bernoulli(rng, spec.probability) ? Uniform(rng, spec.min_s, spec.max_s) : 0.0;
}

}  // namespace

std::vector<RoutePoint> PlanLoopPoints(const WaypointGraph& g, int start_node,
                                       const LoopRouteSpec& spec, double extra_m, Rng& rng) {
  std::vector<Loop> loops;
  for (int c0 = 0; c0 < g.cols; ++c0)
    for (int c1 = c0 + 1; c1 < g.cols; ++c1)
      for (int r0 = 0; r0 < g.rows; ++r0)
        for (int r1 = r0 + 1; r1 < g.rows; ++r1) loops.push_back({c0, r0, c1, r1});
  std::vector<RoutePoint> points = {{g.nodes_m[static_cast<size_t>(start_node)], 0.0}};
  if (loops.empty()) return points;

  const int dominant = Bernoulli(rng, 0.5) ? 1 : -1;
  int current = start_node;
  double total = 0.0;
  std::vector<double> dist;
  std::vector<int> prev;
  auto append = [&](int node) {
    const Eigen::Vector2d& xy = g.nodes_m[static_cast<size_t>(node)];
    total += (xy - points.back().xy_m).norm();
    points.push_back({xy, StopAt(spec.stops, rng)});
  };
  while (total < spec.length_m + extra_m) {
    ShortestPaths(g, current, &dist, &prev);
    std::vector<double> weights;
    std::vector<int> entries;
    double sum = 0.0;
    for (const Loop& loop : loops) {
      int entry = -1;
      for (const int node : Perimeter(g, loop)) {
        if (entry < 0 ||
            dist[static_cast<size_t>(node)] < dist[static_cast<size_t>(entry)] - 1e-9) {
          entry = node;
        }
      }
      const double w = std::exp(-dist[static_cast<size_t>(entry)] / spec.proximity_decay_m);
      weights.push_back(w);
      entries.push_back(entry);
      sum += w;
    }
    double u = Uniform(rng, 0.0, sum);
    size_t pick = 0;
    while (pick + 1 < loops.size() && u >= weights[pick]) u -= weights[pick++];
    const int entry = entries[pick];

    // Drive to the loop along the shortest path.
    std::vector<int> approach;
    for (int v = entry; v != current && v >= 0; v = prev[static_cast<size_t>(v)]) {
      approach.push_back(v);
    }
    std::reverse(approach.begin(), approach.end());
    for (const int v : approach) append(v);

    const std::vector<int> perimeter = Perimeter(g, loops[pick]);
    const int m = static_cast<int>(perimeter.size());
    const int start =
        static_cast<int>(std::find(perimeter.begin(), perimeter.end(), entry) - perimeter.begin());
    const int direction = Bernoulli(rng, spec.same_direction_probability) ? dominant : -dominant;
    int laps = 1;
    while (laps < spec.max_laps && Bernoulli(rng, spec.extra_lap_probability)) ++laps;
    for (int step = 1; step <= laps * m; ++step) {
      append(perimeter[static_cast<size_t>(((start + direction * step) % m + m) % m)]);
    }
    current = entry;
  }
  return points;
}

Route PlanLoopRoute(const WaypointGraph& graph, int start_node, const LoopRouteSpec& spec,
                    Rng& rng) {
  // Fillets cut corners, so plan some metres beyond the length and cut after smoothing.
  const double extra_m = 0.1 * spec.length_m + 20.0;
  return BuildRoute(PlanLoopPoints(graph, start_node, spec, extra_m, rng), spec.fillet_radius_m,
                    spec.length_m);
}

Route PlanCorridorRoute(const CorridorRouteSpec& spec, Rng& rng) {
  std::vector<RoutePoint> points;
  double x = spec.x_min_m;
  int direction = 1;
  points.push_back({{x, spec.y_m}, 0.0});
  double total = 0.0;
  while (total < spec.length_m + 10.0) {
    const double lo = direction > 0 ? x + spec.min_leg_m : spec.x_min_m;
    const double hi = direction > 0 ? spec.x_max_m : x - spec.min_leg_m;
    const double next = Uniform(rng, lo, std::max(lo, hi));
    total += std::abs(next - x);
    x = next;
    points.push_back({{x, spec.y_m}, StopAt(spec.stops, rng)});
    direction = -direction;
  }
  return BuildRoute(points, 0.5, spec.length_m);
}

}  // namespace tagfleet::sim
