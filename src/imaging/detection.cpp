#include "imaging/detection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "core/log.hpp"
#include "imaging/cell_grid.hpp"
#include "imaging/line_filter.hpp"
#include "imaging/markers.hpp"
#include "imaging/measure.hpp"
#include "imaging/parallel.hpp"
#include "imaging/ring_assign.hpp"
#include "imaging/ring_checks.hpp"
#include "imaging/ring_deform.hpp"
#include "imaging/ring_fit.hpp"
#include "imaging/separation.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {
namespace {

void validate(const Image2D& view, const DetectionContext& ctx) {
  require(!view.empty() && view.width > 0 && view.height > 0,
          "detect_stents: expected a non-empty view, found ", view.width, " x ", view.height, " with ",
          view.pixels.size(), " pixels");
  require(view.pixels.size() == static_cast<std::size_t>(view.width) * view.height,
          "detect_stents: view of ", view.width, " x ", view.height, " holds ", view.pixels.size(),
          " pixels, expected ", static_cast<std::size_t>(view.width) * view.height);
  require(view.width == ctx.image_width_px && view.height == ctx.image_height_px,
          "detect_stents: the view is ", view.width, " x ", view.height, " px but the camera's detector is ",
          ctx.image_width_px, " x ", ctx.image_height_px, " px");
  require_positive(view.spacing_mm.x(), "detect_stents: view pixel pitch (u), mm");
  require_positive(view.spacing_mm.y(), "detect_stents: view pixel pitch (v), mm");
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < view.pixels.size(); ++i) {
    const float x = view.pixels[i];
    require(std::isfinite(x), "detect_stents: view pixel (", i % view.width, ", ", i / view.width,
            ") is not finite");
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  require(hi > lo, "detect_stents: the view is uniform (every pixel = ", lo, "): nothing to detect");
  require(lo >= 0.0f, "detect_stents: expected intensities >= 0 (transmitted X-rays), found ", lo);

  require(!ctx.paths.empty(), "detect_stents: the context has no projected centerline line");
  for (std::size_t p = 0; p < ctx.paths.size(); ++p) {
    const auto& path = ctx.paths[p];
    require(path.points_px.size() >= 2 && path.arc_mm.size() == path.points_px.size() &&
                path.px_per_mm.size() == path.points_px.size(),
            "detect_stents: centerline line ", p, ": expected >= 2 points with one arc length and one scale each, found ",
            path.points_px.size(), " points, ", path.arc_mm.size(), " arc lengths, ", path.px_per_mm.size(), " scales");
    require(path.radius_mm.empty() || path.radius_mm.size() == path.points_px.size(), "detect_stents: centerline line ",
            p, ": expected no lumen radii or one per point, found ", path.radius_mm.size(), " for ", path.points_px.size(),
            " points");
    require(path.points_mm.empty() || path.points_mm.size() == path.points_px.size(), "detect_stents: centerline line ",
            p, ": expected no 3D points or one per point, found ", path.points_mm.size(), " for ", path.points_px.size(),
            " points");
    for (std::size_t i = 0; i < path.points_mm.size(); ++i)
      require(path.points_mm[i].allFinite(), "detect_stents: centerline line ", p, " 3D point ", i, " is not finite");
    for (std::size_t i = 0; i < path.radius_mm.size(); ++i)
      require_positive(path.radius_mm[i], cat("detect_stents: centerline line ", p, " point ", i, " radius_mm"));
    for (std::size_t i = 0; i < path.points_px.size(); ++i) {
      require(path.points_px[i].allFinite() && std::isfinite(path.arc_mm[i]),
              "detect_stents: centerline line ", p, " point ", i, " is not finite");
      require_positive(path.px_per_mm[i], cat("detect_stents: centerline line ", p, " point ", i, " px_per_mm"));
      require(i == 0 || path.arc_mm[i] >= path.arc_mm[i - 1], "detect_stents: centerline line ", p,
              ": arc length decreases at point ", i);
    }
  }
  require(!ctx.stents.empty(), "detect_stents: the device has no stent");
  require(!ctx.branches.empty(), "detect_stents: the context has no branch");
  std::vector<int> seen(ctx.stents.size(), 0);
  for (std::size_t b = 0; b < ctx.branches.size(); ++b) {
    double prev = -std::numeric_limits<double>::infinity();
    for (int i : ctx.branches[b].stents) {
      require(i >= 0 && i < static_cast<int>(ctx.stents.size()), "detect_stents: branch '", ctx.branches[b].id,
              "' lists stent ", i, ", the device has ", ctx.stents.size());
      ++seen[static_cast<std::size_t>(i)];
      const auto& st = ctx.stents[static_cast<std::size_t>(i)];
      require(st.branch == static_cast<int>(b), "detect_stents: stent ", i, " is on branch ", st.branch,
              " but listed by branch ", b);
      require(st.position_mm > prev, "detect_stents: branch '", ctx.branches[b].id,
              "': stents must be listed proximal to distal, stent ", i, " at ", st.position_mm, " mm follows ", prev, " mm");
      prev = st.position_mm;
      require_positive(st.height_mm, cat("detect_stents: stent ", i, " height_mm"));
      require_positive(st.diameter_mm, cat("detect_stents: stent ", i, " diameter_mm"));
      require(st.peaks >= 0 && (st.wire_mm.empty() || st.peaks >= 1), "detect_stents: stent ", i, " has a wire model of ",
              st.wire_mm.size(), " points but ", st.peaks, " peaks (expected >= 1)");
      for (const Vec3& w : st.wire_mm)
        require(w.allFinite(), "detect_stents: stent ", i, "'s wire model has a non-finite point");
      require(st.marker_positions_mm.empty() || st.marker_positions_mm.size() == static_cast<std::size_t>(st.markers),
              "detect_stents: stent ", i, " has ", st.markers, " marker(s) but ", st.marker_positions_mm.size(),
              " expected marker position(s)");
    }
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    require(seen[i] == 1, "detect_stents: stent ", i, " is listed by ", seen[i], " branches, expected 1");
  require(!ctx.branches.front().stents.empty(), "detect_stents: the main branch has no stent");
  require(ctx.projection.allFinite(), "detect_stents: the context's projection matrix is not finite");
  require_positive(ctx.wire_diameter_mm, "detect_stents: wire_diameter_mm");
  require_positive(ctx.marker_diameter_mm, "detect_stents: marker_diameter_mm");
}

// A leg's ring's measures by its deformed model (end widths, px), and why they and its rigid
// model's (end widths `model_dp`, `model_dd`, centre) disagree beyond
// DetectionParams::leg_measure_agreement and leg_center_agreement_px ("" where they agree).
struct LegMeasures {
  double dp = 0.0, dd = 0.0;
  std::string doubt;
};
LegMeasures leg_measures(const StentRegion& r, const DetectionParams& params, double model_dp, double model_dd) {
  LegMeasures m;
  if (r.deformed_curve_px.size() < 3) {
    m.doubt = "its leg ring's model could not be deformed onto its wire, which a leg's ring is measured by";
    return m;
  }
  m.dp = end_width(r.deformed_curve_px, r.axis_prior_px, params.end_band_fraction, false, r.sin_tilt);
  m.dd = end_width(r.deformed_curve_px, r.axis_prior_px, params.end_band_fraction, true, r.sin_tilt);
  const double off = std::max(std::abs(m.dp / model_dp - 1.0), std::abs(m.dd / model_dd - 1.0));
  const double moved_px = (r.deformed_center_px - r.center_px).norm();
  if (off > params.leg_measure_agreement || moved_px > params.leg_center_agreement_px)
    m.doubt = cat("its leg ring's rigid and deformed models disagree: d_p ", fixed(model_dp, 1), " / ", fixed(m.dp, 1),
                  " px, d_d ", fixed(model_dd, 1), " / ", fixed(m.dd, 1), " px, centres ", fixed(moved_px, 2),
                  " px apart (expected within ", fixed(100.0 * params.leg_measure_agreement, 0), " % and ",
                  fixed(params.leg_center_agreement_px, 2), " px)");
  return m;
}

// Count-only markers: each goes to the observed stent whose hull holds it, or the nearest
// within `reach_px` (markers sit on the graft, close to the hull).
void assign_markers_by_hull(const std::vector<Vec2>& markers, double reach_px, std::vector<StentObservation>& obs,
                            int& unassigned) {
  for (const Vec2& m : markers) {
    double best = std::numeric_limits<double>::infinity();
    int owner = -1;
    for (const auto& o : obs) {
      if (!o.observed || o.hull_px.size() < 3) continue;
      // Distance from m to the hull polygon, 0 inside.
      bool inside = true;
      double dmin = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < o.hull_px.size(); ++k) {
        const Vec2 a = o.hull_px[k], e = o.hull_px[(k + 1) % o.hull_px.size()] - a;
        const double cross = e.x() * (m - a).y() - e.y() * (m - a).x();
        inside = inside && cross >= 0.0;  // positive shoelace orientation
        const double t = std::clamp((m - a).dot(e) / std::max(1e-12, e.squaredNorm()), 0.0, 1.0);
        dmin = std::min(dmin, (m - a - t * e).norm());
      }
      const double d = inside ? 0.0 : dmin;
      if (d < best) { best = d; owner = o.stent_index; }
    }
    if (owner >= 0 && best <= reach_px) {
      obs[static_cast<std::size_t>(owner)].markers_px.push_back(m);
      obs[static_cast<std::size_t>(owner)].marker_indices.push_back(-1);
    } else {
      ++unassigned;
    }
  }
}

// A leg's end ring that is not observed but carries the device's one marker there (the
// contralateral gate's end ring) is given the strongest blob left (`used` unset) within its
// reach of its ring fit and not too far back along its axis — one of the `strongest` first
// blobs, so a marker, not a wire crossing — and stays not observed: the marker is a landmark
// of that ring, its wire is not measured (DetectionParams::markers_of_unobserved_leg_ends).
void assign_leg_end_markers(const DetectionContext& ctx, const DetectionParams& params, const std::vector<StentRegion>& regions,
                            const std::vector<Vec2>& blobs, std::size_t strongest, std::vector<char>& used,
                            std::vector<StentObservation>& obs) {
  for (std::size_t bi = 1; bi < ctx.branches.size(); ++bi) {
    if (ctx.branches[bi].stents.empty()) continue;
    const std::size_t i = static_cast<std::size_t>(ctx.branches[bi].stents.back());
    const ExpectedStent& st = ctx.stents[i];
    const StentRegion& r = regions[i];
    if (obs[i].observed || st.marker_positions_mm.size() != 1 || !(r.px_per_mm > 0.0)) continue;
    const double reach_px = (0.5 * st.diameter_mm + st.height_mm) * r.px_per_mm;
    const double back_px = params.leg_end_marker_back_heights * st.height_mm * r.px_per_mm;
    for (std::size_t k = 0; k < strongest; ++k) {  // strongest first
      const Vec2 d = blobs[k] - r.center_px;
      const double along_px = d.dot(r.axis_prior_px);
      if (used[k] || d.norm() > reach_px || along_px < -back_px) continue;
      obs[i].markers_px.push_back(blobs[k]);
      obs[i].marker_indices.push_back(0);
      used[k] = 1;
      log::debug("detect_stents: stent ", i, " (not observed): its marker at (", fixed(blobs[k].x(), 2), " ",
                 fixed(blobs[k].y(), 2), "), ", fixed(d.norm(), 1), " px from its ring fit, ",
                 fixed(along_px / r.px_per_mm, 1), " mm along its axis");
      break;
    }
  }
}

// Replaces each region by the wire its fitted ring model explains (ring_fit.hpp), with the
// fit's pose as prior; a ring whose model does not sit on the wire gets the reason instead.
void refine_with_ring_fit(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params,
                          const std::vector<Vec2>& marker_blobs, std::vector<StentRegion>& regions) {
  const double ppm = typical_px_per_mm(ctx);
  const double wire_px = ctx.wire_diameter_mm * ppm;
  const double near_px = 1.0 + 0.5 * wire_px;
  std::vector<RingFit> fits = fit_rings(map, ctx, regions, near_px, marker_blobs, params.marker_anchor_mm, params.coned_fits,
                                     params.place_by_markers_alone);
  if (std::none_of(fits.begin(), fits.end(), [](const RingFit& f) { return f.fitted; })) return;  // no model: step 8 stands
  std::vector<std::string> status(fits.size());
  for (std::size_t i = 0; i < fits.size(); ++i)
    if (fits[i].fitted) status[i] = ring_status(fits[i], params);
  // Which rings have another branch's rings over them (a leg's gate inside the main body's
  // distal rings).
  std::vector<Eigen::AlignedBox2d> box(fits.size());
  for (std::size_t i = 0; i < fits.size(); ++i)
    for (const Vec2& q : fits[i].curve_px) box[i].extend(q);
  // The legs' gates begin inside the main body's distal ring, whatever their fits say.
  std::vector<char> under_other_branch(fits.size(), 0);
  if (ctx.branches.size() > 1 && !ctx.branches[0].stents.empty())
    under_other_branch[static_cast<std::size_t>(ctx.branches[0].stents.back())] = 1;
  for (std::size_t i = 0; i < fits.size(); ++i)
    for (std::size_t j = 0; j < fits.size(); ++j)
      if (j != i && fits[i].fitted && fits[j].fitted && ctx.stents[j].branch != ctx.stents[i].branch && box[i].intersects(box[j]))
        under_other_branch[i] = 1;
  // Under another branch's rings the ring's pixels are cut to its model (below), so their
  // hull cannot check a loose model's measures: only a close fit is trusted there
  // (bifurcated-20 s9's distal ring, where the legs' gates open: 109 px wide in truth,
  // fitted at 0.74 px² and at its unloaded radius, model and cut hull 98–101 px, 7–10 %
  // narrow, its centre within 0.7 px: only the diameters show it).
  std::vector<char> needs_close_fit(fits.size(), 0);
  for (std::size_t i = 0; i < fits.size(); ++i) {
    needs_close_fit[i] = fits[i].fitted && ctx.stents[i].branch == 0 && under_other_branch[i];
    if (needs_close_fit[i] && status[i].empty() && !fits_closely(fits[i], params, params.under_branch_max_ring_cost_px2))
      status[i] = cat("under the other branches' rings its ring model does not fit closely: ", fixed(fits[i].cost, 2),
                      " px², expected <= ", fixed(params.under_branch_max_ring_cost_px2, 2),
                      " px² (its wire there is cut to the model, which nothing else checks)");
  }
  // A ring off its place between its neighbours is refused; one refused for its fit is refitted
  // where its trusted neighbours put it; a ring rescued so may show its neighbour off its
  // place (bifurcated-20 s9: ring 4 fitted 0.13 px², 3.2 px off, beside ring 3 refused until
  // refitted), which is then refitted too. Three rounds at most.
  // Returns how many rings the rounds rescued.
  auto refit_rounds = [&] {
    int rescued = 0;
    for (int round = 0; round < 3 && params.refit_between_neighbours; ++round) {
      const int r = refit_between_neighbours(map, ctx, params, near_px, needs_close_fit, fits, status);
      rescued += r;
      if (r == 0 || refuse_off_spacing(ctx, fits, params, status) == 0) break;
    }
    return rescued;
  };
  // Where a ring's markers say it is not, it is refitted there first: its neighbours are
  // then placed from it (oblique s27: a tilted neck's rings slid a ring apart).
  if (params.refit_by_markers) refit_by_markers(map, ctx, params, near_px, marker_blobs, fits, status);
  refuse_off_spacing(ctx, fits, params, status);
  if (params.refit_refused_in_place && refit_refused_in_place(map, ctx, params, near_px, needs_close_fit, fits, status) > 0)
    refuse_off_spacing(ctx, fits, params, status);
  refit_rounds();
  // Tightened rings are close neighbours, which may place a refused ring by its close side
  // (fenestrated s24: ring 3 tightened 0.24 -> 0.02 px² places ring 4, refused next to the
  // chain's loose last ring 5); a ring rescued so may then arbitrate a loose neighbour's
  // tightening (tighten_loose_fits: ring 5's refit on its truth, 1.5 mm off its loose fit).
  for (int pass = 0; pass < 2 && params.tighten_loose_fits; ++pass)
    if (tighten_loose_fits(map, ctx, params, near_px, fits, status) == 0 || refit_rounds() == 0) break;
  if (params.refit_off_middle && !ctx.branches.empty()) refit_off_middle(map, ctx, params, near_px, needs_close_fit, fits, status);
  // Last: a very close fit of a main ring that overlaps its neighbours (refused for its own
  // wire alone) is trusted, its spacing then checked (DetectionParams::overlap_close_fit_cost_px2).
  const std::vector<char> overlapping_close = trust_overlapping_close_fits(ctx, params, fits, status);
  // Its model gives the ring's measures and its wire is cut to it: a close fit, or one of those.
  auto measured_as_close = [&](std::size_t i) {
    return fits_closely(fits[i], params) || overlapping_close[i] ||
           (needs_close_fit[i] && fits_closely(fits[i], params, params.under_branch_max_ring_cost_px2));
  };
  // A ring's wire is followed past its model's reach only when its neighbours' models are
  // trusted: next to a ring whose model is off its wire, that wire is nearest to it.
  auto trusted = [&](std::size_t i) { return fits[i].fitted && status[i].empty(); };
  std::vector<double> grow(fits.size(), params.ring_grow_mm * ppm);
  for (const BranchContext& b : ctx.branches)
    for (std::size_t k = 0; k < b.stents.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(b.stents[k]);
      if ((k > 0 && !trusted(static_cast<std::size_t>(b.stents[k - 1]))) ||
          (k + 1 < b.stents.size() && !trusted(static_cast<std::size_t>(b.stents[k + 1]))))
        grow[i] = 0.0;
    }
  // Nor where another branch's rings lie over it (a leg's gate inside the main body's
  // distal rings): their wire is nearest to it where their own fits are off.
  for (std::size_t i = 0; i < fits.size(); ++i)
    if (under_other_branch[i]) grow[i] = 0.0;
  // A leg's ring is observed where its leg's chain of fits vouches for its index and place
  // and its model, fitting closely, gives its measures.
  const std::vector<std::string> leg_doubt = vouch_leg_rings(map, ctx, params, near_px, fits, status, under_other_branch);
  auto leg_observable = [&](std::size_t i) {
    return fits[i].fitted && leg_doubt[i].empty() && fits_closely(fits[i], params, params.leg_max_ring_cost_px2);
  };
  std::vector<std::vector<int>> ambiguous;
  const double reach_px = params.ring_reach_px + 0.5 * wire_px;
  std::vector<std::vector<int>> owned = assign_to_rings(map, fits, reach_px, params.ring_margin_px, grow, &ambiguous);
  // Keeps the pixels close to a ring's model `curve` (fitted at `cost` px²): within 0.5 px +
  // half a wire + twice the fit's rms distance of it.
  auto cut_to_curve = [&](std::vector<int>& pixels, const std::vector<Vec2>& curve, double cost) {
    const double close_px = std::min(reach_px, 0.5 + 0.5 * wire_px + 2.0 * std::sqrt(std::max(0.0, cost)));
    const NearCurves model({&curve}, close_px);
    std::erase_if(pixels, [&](int g) { return !model.within(Vec2(g % map.width, g / map.width), close_px); });
  };
  // A main-body ring with another branch's rings over it (the legs' gates in its distal
  // rings) keeps only the wire pixels its model passes close to: the legs' fits there are
  // not trusted, and their proximal apices cross the main ring within the usual reach
  // (measured: 5.1 % of a distal main ring's pixels on the legs' wire).
  // So does a trusted main ring that fits closely (its model gives its measures, and its
  // wire is where its model passes): where neighbours overlap in projection — a sac seen
  // foreshortened — the nearest model is not always the wire's own ring (oblique s27 ring 4:
  // 128 of its 1040 px ring 3's; 12.3 -> 3.4 % of its pixels another's, and the worst on the
  // 135 phantom cases 3.5 -> 3.4 %; no observation or measure changed).
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const bool close_and_trusted = status[i].empty() && measured_as_close(i);
    if (!fits[i].fitted || ctx.stents[i].branch != 0 || !(under_other_branch[i] || close_and_trusted)) continue;
    cut_to_curve(owned[i], fits[i].curve_px, fits[i].cost);
  }
  std::vector<std::size_t> to_deform;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const RingFit& f = fits[i];
    StentRegion& r = regions[i];
    if (f.fitted)
      log::debug("ring fit: stent ", i, ": cost ", fixed(f.cost, 2), " px², ", fixed(100.0 * f.on_own_wire, 0),
                 " % on its own wire, ", fixed(100.0 * f.in_view, 0), " % in view, R ", fixed(f.radius_mm, 2), " mm, h ",
                 fixed(f.height_mm, 2), " mm, centre (", fixed(f.center_px.x(), 1), " ",
                 fixed(f.center_px.y(), 1), ") px, ", owned[i].size(), " px (", ambiguous[i].size(), " ambiguous)",
                 f.reason.empty() ? "" : ": ", f.reason);
    if (!f.fitted) continue;
    // A leg's ring not vouched for is not observed: in the trunk the legs' small rings cross
    // each other and the main body's in projection, and a fit there can sit on the other
    // leg's wire as well as on its own (measured on the bifurcated phantoms: fits at 0.1 px²
    // on 98 % own wire 7 px off the truth); the fit then only takes its wire away from the
    // main body's rings. Nor is the separation's region for it passed off as the ring: it
    // does not tell a leg's rings apart either (one shape, touching).
    if (ctx.stents[i].branch != 0 && !leg_observable(i)) {
      // The ring fit's reason: step 8's region is not what decides a leg stent.
      r.reason = !leg_doubt[i].empty() ? leg_doubt[i]
                   : !status[i].empty() ? status[i]
                   : cat("its ring model does not fit closely enough for a leg's ring (", fixed(f.cost, 2), " px², ",
                         fixed(100.0 * f.on_own_wire, 0), " % on its own wire; expected <= ",
                         fixed(params.leg_max_ring_cost_px2, 2), " px² and >= ",
                         fixed(100.0 * params.min_ring_on_wire_for_center, 0), " %)");
      // Where its fit put it, for the marker of a leg's end (markers_of_unobserved_leg_ends).
      r.center_px = f.center_px;
      r.px_per_mm = f.px_per_mm;
      r.axis_prior_px = f.axis_px;
      continue;
    }
    r.beside_pixels.clear();
    r.pixels = owned[i];
    r.axis_prior_px = f.axis_px;
    r.px_per_mm = f.px_per_mm;
    r.sin_tilt = f.sin_tilt;
    r.center_px = f.center_px;
    // The lumen where the ring was fitted, not where the separation had put it (its device
    // check's upper bound on the diameter).
    if (f.lumen_radius_mm > 0.0) r.lumen_radius_mm = f.lumen_radius_mm;
    // A leg's ring keeps the wire the assignment gives it (not cut to its model) and is
    // measured by its model deformed onto that wire: a pressed leg ring's apices lie off the
    // rigid model's oval (on the 114 bifurcated-family cases of seeds 1–38 with the limb sized
    // to its iliac, of the 207 close leg fits the chain alone vouched for, both diameters
    // within 3 % by the rigid model: 180, by the cut hull: 186, by the deformed model: 201).
    r.leg_ring = ctx.stents[i].branch != 0;
    r.model_fits = measured_as_close(i) && !r.leg_ring;
    r.model_curve_px = f.curve_px;
    r.marker_candidates_px = f.marker_candidates_px;
    r.reason = status[i];
    r.deformed_curve_px.clear();
    // A loose fit may not span its wire; then its model deformed onto the ring's own pixels
    // measures it (detect_stents decides which). Deformed below, ring by ring in parallel.
    if ((params.deform_loose_fits || r.leg_ring) && r.reason.empty() && !r.model_fits) to_deform.push_back(i);
  }
  std::vector<DeformedRing> deformed(to_deform.size());
  for_each_index(to_deform.size(), [&](std::size_t k, std::size_t) {
    const std::size_t i = to_deform[k];
    std::vector<Vec2> wire;
    wire.reserve(owned[i].size());
    for (int g : owned[i]) wire.emplace_back(g % map.width, g / map.width);
    deformed[k] = deform_ring(fits[i], ctx.projection, wire);
  });
  for (std::size_t k = 0; k < to_deform.size(); ++k) {
    const std::size_t i = to_deform[k];
    StentRegion& r = regions[i];
    if (!deformed[k].deformed) continue;
    r.deformed_curve_px = deformed[k].curve_px;
    r.deformed_center_px = deformed[k].centroid_px;
    // A leg's ring's wire, given to it for Stage 2, is the part near its deformed model: the
    // wire the assignment gave it beyond that is its touching neighbours' (measured: 5–11 %
    // of a leg ring's pixels another's without this cut).
    if (r.leg_ring) cut_to_curve(r.pixels, r.deformed_curve_px, fits[i].cost);
  }
}

}  // namespace

std::vector<StentObservation> detect_stents(const Image2D& view, const DetectionContext& ctx,
                                            const DetectionParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(view, ctx);
  const double ppm = typical_px_per_mm(ctx);
  // One wire map per thread, kept between views: its buffers (≈ 20 MB at 1024²) are reused.
  thread_local WireMap map;
  compute_wire_map(view, ctx, params, ppm, map);
  // Straight runs that cannot be a strut (vertebral end plates, edges) are not stent wire.
  {
    double max_strut_mm = 0.0, min_diameter_mm = std::numeric_limits<double>::infinity(), max_ppm = 0.0;
    for (const auto& st : ctx.stents) {
      max_strut_mm = std::max(max_strut_mm, std::hypot(st.height_mm, st.diameter_mm));
      min_diameter_mm = std::min(min_diameter_mm, st.diameter_mm);
    }
    for (const auto& path : ctx.paths) max_ppm = std::max(max_ppm, *std::max_element(path.px_per_mm.begin(), path.px_per_mm.end()));
    LineLimits limits;
    limits.any_direction_px = max_strut_mm * max_ppm;
    // A wire runs across the axis only at an apex or a sinusoid crest: ~2 mm within 2 px.
    limits.across_axis_px = std::min(4.0, 0.3 * min_diameter_mm) * ppm;
    limits.min_area_px = params.min_component_mm * ppm * std::max(1.0, ctx.wire_diameter_mm * ppm);
    remove_long_lines(map, ctx.paths, limits);
  }
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<StentRegion> regions = separate_stents(map, ctx, params);
  const auto t1b = std::chrono::steady_clock::now();
  // Markers first: a gold marker is darker and wider than the wire, and its blob in the
  // wire map would widen the hull and the apparent diameters where it sits on the rim.
  // With expected positions, twice the expected count of blobs may pass: the assignment
  // rejects those no marker explains (a blob as dark as a marker would otherwise push a
  // real one out).
  int expected = 0;
  bool positioned = true;
  for (const auto& st : ctx.stents) {
    expected += st.markers;
    positioned = positioned && (st.markers == 0 || !st.marker_positions_mm.empty());
  }
  std::vector<Vec2> stretched;  // stretched maxima, for the markers the others place
  std::vector<BlobShape> shapes;  // the blobs' shapes, for two markers overlapping in one
  const std::vector<Vec2> markers = detect_markers(map, ppm, ctx.marker_diameter_mm, expected, positioned ? 2 * expected : expected,
                                                   positioned && params.stretched_markers ? &stretched : nullptr,
                                                   positioned && params.marker_pair_shape ? &shapes : nullptr);
  if (!markers.empty() && log::level() <= log::Level::Debug) {  // the list is built only to be logged
    std::string list;
    for (const Vec2& m : markers) list += cat(" (", fixed(m.x(), 1), " ", fixed(m.y(), 1), ")");
    log::debug("detect_stents: ", markers.size(), " marker blobs, strongest first:", list, "; ", stretched.size(), " stretched");
  }
  if (params.ring_fit) {
    // The strongest blobs, as many as the device has markers, anchor the rings' chains.
    const std::vector<Vec2> strongest(markers.begin(), markers.begin() + std::min<std::ptrdiff_t>(expected, static_cast<std::ptrdiff_t>(markers.size())));
    refine_with_ring_fit(map, ctx, params, strongest, regions);
  }
  const auto t2 = std::chrono::steady_clock::now();

  const double marker_clear_px = 0.5 * ctx.marker_diameter_mm * ppm + ctx.wire_diameter_mm * ppm + 1.0;
  // Only the `expected` strongest blobs clear wire pixels: the extra ones let through for
  // the assignment are mostly wire crossings, which are wire.
  const std::size_t clearing = std::min(markers.size(), static_cast<std::size_t>(expected));
  auto on_marker = [&](const Vec2& p) {
    for (std::size_t k = 0; k < clearing; ++k)
      if ((p - markers[k]).norm() <= marker_clear_px) return true;
    return false;
  };

  std::vector<StentObservation> obs(ctx.stents.size());
  // Stent i reported not observed, for `why`: nothing measured is kept.
  auto not_observed = [&](std::size_t i, const std::string& why) {
    StentObservation& o = obs[i];
    const int markers_expected = o.markers_expected;
    o = StentObservation{};
    o.stent_index = static_cast<int>(i);
    o.markers_expected = markers_expected;
    o.reason = why;
  };
  for (std::size_t i = 0; i < obs.size(); ++i) {
    StentObservation& o = obs[i];
    const StentRegion& r = regions[i];
    o.stent_index = static_cast<int>(i);
    o.observed = r.reason.empty();
    o.reason = r.reason;
    if (!o.observed) continue;
    std::vector<double> weights;
    o.wire_pixels_px.reserve(r.pixels.size());
    weights.reserve(r.pixels.size());
    for (int g : r.pixels) {
      const Vec2 p(g % view.width, g / view.width);
      if (on_marker(p)) continue;
      o.wire_pixels_px.push_back(p);
      weights.push_back(map.vesselness[static_cast<std::size_t>(g)]);
    }
    if (o.wire_pixels_px.size() < 3) {
      o.observed = false;
      o.reason = "its wire pixels are all under markers";
      o.wire_pixels_px.clear();
      continue;
    }
    measure_stent(o.wire_pixels_px, weights, r.axis_prior_px, ctx.wire_diameter_mm * r.px_per_mm,
                  params.end_band_fraction, r.sin_tilt, o);
    // Where the ring model sits on the wire, its projected centre is the projection of the
    // stent's barycenter (the model's wire centroid); the hull's area centroid is off it by
    // the hull's asymmetry (detection.hpp). Else the hull's, the method's.
    // Likewise its hull, axis and end widths are the model's projected wire's, measured as
    // the truth's would be (end_width: wire centre to wire centre): the pixels' own hull
    // also holds the wire of the rings crossing it.
    // A looser fit (a ring the rigid model follows less closely: a flare, a pleat) gives
    // the measures only where its model spans the ring's own wire at both ends (end widths
    // at least the hull's): a model left narrower than the wire it sits on, held by a bound
    // or on one side of a wider ring, has its centre pulled to that side (measured on
    // fenestrated s3 rings 4–5, s5 ring 5: 1.4–2.6 px off, d 3–10 % narrow, where the
    // hull was within 1.4 px and 1.5 %), while a model wider than the pixels' hull has
    // wire the assignment missed (oblique s6 ring 2, a flare into the sac: model 0.6 px
    // and 2.3 %, hull 2.1 px and 3.9 %).
    const bool has_model = r.model_curve_px.size() >= 3;
    const double model_dp =
        has_model ? end_width(r.model_curve_px, r.axis_prior_px, params.end_band_fraction, false, r.sin_tilt) : 0.0;
    const double model_dd =
        has_model ? end_width(r.model_curve_px, r.axis_prior_px, params.end_band_fraction, true, r.sin_tilt) : 0.0;
    const bool spans = model_dp >= o.proximal_diameter_px && model_dd >= o.distal_diameter_px;
    // A loose model that does not span its wire, deformed onto it (a pressed, irregular
    // ring): its deformed wire measures the ring (DetectionParams::deform_loose_fits) —
    // unless it came out wider than the unloaded ring, which no deployed ring is: then
    // clutter widened it and the hull, and the rigid model, held by the device's radius,
    // measures the ring (DetectionParams::max_deformed_over_unloaded).
    bool deformed = has_model && !r.model_fits && !spans && r.deformed_curve_px.size() >= 3;
    double deformed_dp = 0.0, deformed_dd = 0.0;
    bool wider_than_unloaded = false;
    if (deformed) {
      deformed_dp = end_width(r.deformed_curve_px, r.axis_prior_px, params.end_band_fraction, false, r.sin_tilt);
      deformed_dd = end_width(r.deformed_curve_px, r.axis_prior_px, params.end_band_fraction, true, r.sin_tilt);
      const double widest_px = (1.0 + params.max_deformed_over_unloaded) * ctx.stents[i].diameter_mm * r.px_per_mm;
      wider_than_unloaded = std::max(deformed_dp, deformed_dd) > widest_px;
      deformed = !wider_than_unloaded;
      // At an end where the ring's wire reaches beyond the rigid model (the reason it was
      // deformed), the deformed model is no narrower than the rigid one: narrower, it was
      // pulled inwards — onto other rings' crossing struts or noise — and the rigid width
      // stands (DetectionParams::deformed_no_narrower).
      if (params.deformed_no_narrower) {
        if (model_dp < o.proximal_diameter_px) deformed_dp = std::max(deformed_dp, model_dp);
        if (model_dd < o.distal_diameter_px) deformed_dd = std::max(deformed_dd, model_dd);
      }
    }
    if (has_model)
      log::debug("measures: stent ", i, ": hull (", fixed(o.barycenter_px.x(), 2), " ", fixed(o.barycenter_px.y(), 2),
                 ") d_p ", fixed(o.proximal_diameter_px, 2), " d_d ", fixed(o.distal_diameter_px, 2), " px; model (",
                 fixed(r.center_px.x(), 2), " ", fixed(r.center_px.y(), 2), ") d_p ", fixed(model_dp, 2), " d_d ",
                 fixed(model_dd, 2), " px", deformed || wider_than_unloaded ? cat("; deformed d_p ", fixed(deformed_dp, 2), " d_d ", fixed(deformed_dd, 2), " px") : std::string(),
                 ": ", r.leg_ring ? "leg ring: deformed model, if it agrees" : r.model_fits ? "close fit" : spans ? "loose fit spanning its wire" : deformed ? "deformed model" : wider_than_unloaded ? "deformed model wider than the unloaded ring: model" : "hull");
    // The measures from a projected model wire (the fitted axis itself: the hull's thinnest
    // direction is flat-bottomed for a tilted ring's elliptic caps, a few degrees off).
    auto measure_by = [&](const std::vector<Vec2>& curve, const Vec2& center, double dp, double dd, Measures how) {
      StentObservation m;
      measure_stent(curve, std::vector<double>(curve.size(), 1.0), r.axis_prior_px, 0.0, params.end_band_fraction, r.sin_tilt, m);
      o.hull_px = m.hull_px;
      o.axis_direction_px = r.axis_prior_px;
      o.proximal_center_px = m.proximal_center_px;
      o.distal_center_px = m.distal_center_px;
      o.proximal_diameter_px = dp;
      o.distal_diameter_px = dd;
      o.barycenter_px = center;
      o.model_wire_px = curve;
      o.measured_by = how;
    };
    if (r.leg_ring) {
      // Two measures of a leg's ring: its rigid model and that model deformed onto its wire.
      // Where they differ by more than the issue's own tolerance (or the deformation failed),
      // one of them is off and neither is passed off as the ring.
      const LegMeasures leg = leg_measures(r, params, model_dp, model_dd);
      if (!leg.doubt.empty()) {
        o = StentObservation{};
        o.stent_index = static_cast<int>(i);
        o.reason = leg.doubt;
        continue;
      }
      measure_by(r.deformed_curve_px, r.deformed_center_px, leg.dp, leg.dd, Measures::deformed_model);
    } else if (has_model && (r.model_fits || spans || wider_than_unloaded))
      measure_by(r.model_curve_px, r.center_px, model_dp, model_dd, Measures::model);
    else if (deformed)
      measure_by(r.deformed_curve_px, r.deformed_center_px, deformed_dp, deformed_dd, Measures::deformed_model);
    // Never a silent wrong answer: a geometry the device cannot have is reported instead.
    std::string inconsistent =
        check_against_device(o, ctx.stents[i], r.px_per_mm, r.sin_tilt, ctx.wire_diameter_mm * r.px_per_mm,
                             r.lumen_radius_mm);
    // With the pieces beside the ring too: the device check sees all the wire it saw before
    // they were set aside, so a neighbour's wire among them still refuses the stent.
    if (inconsistent.empty() && !r.beside_pixels.empty()) {
      StentObservation all = o;
      std::vector<double> all_weights = weights;
      for (int g : r.beside_pixels) {
        const Vec2 p(g % view.width, g / view.width);
        if (on_marker(p)) continue;
        all.wire_pixels_px.push_back(p);
        all_weights.push_back(map.vesselness[static_cast<std::size_t>(g)]);
      }
      measure_stent(all.wire_pixels_px, all_weights, r.axis_prior_px, ctx.wire_diameter_mm * r.px_per_mm,
                    params.end_band_fraction, r.sin_tilt, all);
      inconsistent = check_against_device(all, ctx.stents[i], r.px_per_mm, r.sin_tilt,
                                          ctx.wire_diameter_mm * r.px_per_mm, r.lumen_radius_mm);
    }
    if (!inconsistent.empty()) not_observed(i, inconsistent);
  }

  int unassigned = 0;
  for (auto& o : obs) o.markers_expected = ctx.stents[static_cast<std::size_t>(o.stent_index)].markers;
  if (positioned) {
    std::vector<MarkerModel> models;
    for (const auto& o : obs) {
      const ExpectedStent& st = ctx.stents[static_cast<std::size_t>(o.stent_index)];
      if (!o.observed || st.marker_positions_mm.empty()) continue;
      const StentRegion& r = regions[static_cast<std::size_t>(o.stent_index)];
      const double radius = 0.5 * st.diameter_mm;
      const double lumen = r.path >= 0 ? lumen_radius_at(ctx.paths[static_cast<std::size_t>(r.path)], r.s_center_mm, 0.0) : 0.0;
      models.push_back({o.stent_index, o.barycenter_px, o.axis_direction_px, r.px_per_mm, r.sin_tilt, radius,
                        lumen > 0.0 ? std::min(radius, lumen) : radius, st.height_mm, st.marker_positions_mm,
                        params.markers_from_ring_pose ? r.marker_candidates_px : std::vector<std::vector<Vec2>>{}});
    }
    std::vector<double> pose_offset_px;
    const std::vector<AssignedMarker> found =
        assign_markers(markers, models, params.marker_match_mm, ctx.marker_diameter_mm * ppm, &pose_offset_px, &stretched, &shapes);
    // A stent whose markers lie farther off its pose, on average, than the assignment's reach
    // is not where its ring model says (oblique s27 ring 0: a loose fit 15.6 px off its
    // truth, its 4 markers 9.0 px off their predictions, reach 6.8 px; every other stent of
    // the 135 phantom cases: ≤ 2.8 px, ≤ 0.45 × the reach).
    for (std::size_t k = 0; k < models.size(); ++k) {
      const double reach_px = params.marker_match_mm * models[k].px_per_mm;
      if (pose_offset_px[k] > reach_px)
        not_observed(static_cast<std::size_t>(models[k].stent),
                     cat("its markers lie ", fixed(pose_offset_px[k], 1), " px off where its ring model puts them (expected within ",
                         fixed(reach_px, 1), " px): its ring model is not where the stent is"));
    }
    std::vector<char> used(markers.size(), 0);
    for (const AssignedMarker& a : found) {
      if (!obs[static_cast<std::size_t>(a.stent)].observed) continue;  // refused by its markers
      StentObservation& o = obs[static_cast<std::size_t>(a.stent)];
      o.markers_px.push_back(a.position_px);
      o.marker_indices.push_back(a.marker);
      if (a.blob >= 0) used[static_cast<std::size_t>(a.blob)] = 1;
    }
    if (params.markers_of_unobserved_leg_ends) assign_leg_end_markers(ctx, params, regions, markers, clearing, used, obs);
    unassigned = static_cast<int>(std::count(used.begin(), used.end(), 0));
  } else {
    assign_markers_by_hull(markers, 2.0 * ctx.marker_diameter_mm * ppm, obs, unassigned);
  }
  // A main ring whose model fits only loosely is trusted beside an observed neighbour, not
  // alone: nothing then checks its place along the chain (oblique s27 ring 1: 0.64 px², 22.8
  // px off its truth, between ring 0 refused by its markers and ring 2 refused for its fit;
  // low-dose s9 ring 0: 0.68 px², 2.4 px off, 5.7 % on a diameter).
  if (!ctx.branches.empty() && ctx.branches[0].stents.size() > 1) {
    const std::vector<int>& chain = ctx.branches[0].stents;
    std::vector<char> observed(obs.size(), 0);
    for (std::size_t i = 0; i < obs.size(); ++i) observed[i] = obs[i].observed;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(chain[k]);
      if (!observed[i] || regions[i].model_fits || regions[i].model_curve_px.size() < 3) continue;
      const bool before = k > 0 && observed[static_cast<std::size_t>(chain[k - 1])];
      const bool after = k + 1 < chain.size() && observed[static_cast<std::size_t>(chain[k + 1])];
      if (!before && !after)
        not_observed(i, "its ring model fits only loosely and neither neighbour on its branch is observed: nothing checks its place");
    }
  }
  const auto t3 = std::chrono::steady_clock::now();
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  log::debug("detect_stents: wire map ", ms(t0, t1), " ms, separation ", ms(t1, t1b), " ms, ring fit ", ms(t1b, t2),
             " ms, measures and markers ",
             ms(t2, t3), " ms");
  if (unassigned > 0) log::debug("detect_stents: ", unassigned, " marker candidate(s) rejected: near no expected marker of an observed stent");
  for (const auto& o : obs)
    if (o.markers_expected > 0)
      log::debug("detect_stents: stent ", o.stent_index, ": ", o.markers_px.size(), " of ", o.markers_expected, " markers found");
  return obs;
}

}  // namespace evar::imaging
