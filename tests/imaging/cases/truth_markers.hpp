#pragma once
// Where the phantom put the radio-opaque markers of a deployed stent. truth.json holds the
// deployed wire but not the markers; the phantom carries each marker from the undeployed
// stent to the deployed one with phantom::carry_point (a weighted rigid fit of the beam's
// rest nodes onto their deployed positions). Both are recovered here: the rest nodes are
// device::discretize's nodes (stent local frame — carry_point is invariant to a rigid
// motion of the rest configuration, so the true pose is not needed), and the deployed nodes
// are points of truth `points_mm`, which phantom::sample_ring writes node by node, each
// element cut into ceil(1.1 · chord / 0.5 mm) pieces. Header-only.
#include <cmath>
#include <optional>
#include <vector>

#include "core/types.hpp"
#include "device/beam_mesh.hpp"
#include "device/device.hpp"
#include "io/truth_spec.hpp"
#include "phantom/truth.hpp"

namespace evar::test {

/// The deployed beam nodes inside `points_mm` (sample_ring's output for a ring of
/// `node_count` nodes, spacing 0.5 mm), or nullopt if the walk does not account for every
/// point exactly. `rest_nodes` (the undeployed nodes) give each element's expected piece
/// count; a deployed element whose chord crossed a piece boundary is found by trying ±1.
inline std::optional<std::vector<Vec3>> deployed_nodes(const std::vector<Vec3>& points_mm,
                                                       const std::vector<Vec3>& rest_nodes) {
  const std::size_t n = rest_nodes.size();
  auto pieces = [](double chord) { return std::max(1, static_cast<int>(std::ceil(1.1 * chord / 0.5))); };
  std::vector<Vec3> nodes;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (j >= points_mm.size()) return std::nullopt;
    nodes.push_back(points_mm[j]);
    const int expected = pieces((rest_nodes[(i + 1) % n] - rest_nodes[i]).norm());
    int found = 0;
    for (const int k : {expected, expected - 1, expected + 1}) {
      if (k < 1) continue;
      const std::size_t next = j + static_cast<std::size_t>(k);
      const Vec3& end = next == points_mm.size() ? points_mm.front() : points_mm[std::min(next, points_mm.size() - 1)];
      if (next <= points_mm.size() && pieces((end - points_mm[j]).norm()) == k) { found = k; break; }
    }
    if (found == 0) return std::nullopt;
    j += static_cast<std::size_t>(found);
  }
  if (j != points_mm.size()) return std::nullopt;
  return nodes;
}

/// Markers of one stent, world mm: its own, then those on its fenestrations' rims (the
/// phantom's order), or nullopt if the deployed nodes could not be recovered.
struct StentMarkerTruth {
  std::vector<Vec3> markers_mm;
  std::vector<Vec3> fenestration_centers_mm;  ///< for checking against truth.json
};

inline std::optional<StentMarkerTruth> stent_marker_truth(const device::Stent& stent, const io::TruthStent& truth) {
  const std::vector<Vec3> rest = device::discretize(stent.path).nodes_mm;
  const auto nodes = deployed_nodes(truth.points_mm, rest);
  if (!nodes) return std::nullopt;
  StentMarkerTruth out;
  for (const Vec3& m : stent.markers_mm) out.markers_mm.push_back(phantom::carry_point(m, rest, *nodes));
  for (const auto& f : stent.fenestrations) {
    for (const Vec3& m : f.markers_mm) out.markers_mm.push_back(phantom::carry_point(m, rest, *nodes));
    out.fenestration_centers_mm.push_back(phantom::carry_point(f.center_mm, rest, *nodes));
  }
  return out;
}

}  // namespace evar::test
