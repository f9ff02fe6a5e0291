#include "imaging/ring_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/log.hpp"
#include "imaging/cell_grid.hpp"
#include "imaging/measure.hpp"

namespace evar::imaging {
namespace {

// A refit is held within this × the ring's height of where it is started (2 mm for the main
// body's rings; the deployed spacing is within 0.17 mm of the sewn one).
constexpr double kHold = 0.2;

// Where ring k of branch b belongs by its trusted neighbours' fits (`trusted`, per stent)
// and the device's spacing (branch_position_mm): between the neighbours on both sides, or
// a spacing on from a neighbour on one side along the chain's direction there (that
// neighbour and the next one on its side) or, for want of it, along the neighbour's fitted
// axis. `dir`: the chain's direction at the ring, proximal -> distal.
struct SpacingPlace {
  bool known = false;
  int neighbours = 0;  ///< how well it is known: 1 one neighbour and its axis, 2 two on one side, 3 one on each side
  Vec3 center_mm = Vec3::Zero(), dir = Vec3::UnitZ();
};
SpacingPlace place_between(const DetectionContext& ctx, const std::vector<RingFit>& fits, const BranchContext& b,
                           std::size_t k, const std::vector<char>& trusted) {
  SpacingPlace out;
  auto ok = [&](long m) { return m >= 0 && m < static_cast<long>(b.stents.size()) && trusted[static_cast<std::size_t>(b.stents[static_cast<std::size_t>(m)])]; };
  auto at = [&](long m) { return static_cast<std::size_t>(b.stents[static_cast<std::size_t>(m)]); };
  const long kk = static_cast<long>(k);
  const double s_i = branch_position_mm(ctx.stents[at(kk)]);
  if (ok(kk - 1) && ok(kk + 1)) {
    const RingFit &fp = fits[at(kk - 1)], &fq = fits[at(kk + 1)];
    const double sp = branch_position_mm(ctx.stents[at(kk - 1)]), sq = branch_position_mm(ctx.stents[at(kk + 1)]);
    out.center_mm = fp.center_mm + (fq.center_mm - fp.center_mm) * ((s_i - sp) / (sq - sp));
    out.dir = (fq.center_mm - fp.center_mm).normalized();
    out.known = true;
    out.neighbours = 3;  // both sides: better than one side's two
    return out;
  }
  for (const long side : {-1L, 1L}) {
    if (!ok(kk + side)) continue;
    const RingFit& f = fits[at(kk + side)];
    Vec3 dir = f.axis;  // proximal -> distal
    out.neighbours = 1;
    if (ok(kk + 2 * side)) {
      dir = (side < 0 ? f.center_mm - fits[at(kk + 2 * side)].center_mm : fits[at(kk + 2 * side)].center_mm - f.center_mm).normalized();
      out.neighbours = 2;
    }
    out.center_mm = f.center_mm + (s_i - branch_position_mm(ctx.stents[at(kk + side)])) * dir;
    out.dir = dir;
    out.known = true;
    return out;
  }
  return out;
}

// Where ring k of branch b belongs by its close neighbours alone, when `place` has
// neighbours on both sides and one of them fits only loosely (else not known).
SpacingPlace place_by_close_side(const DetectionContext& ctx, const DetectionParams& params, const std::vector<RingFit>& fits,
                                 const BranchContext& b, std::size_t k, const std::vector<char>& trusted,
                                 const SpacingPlace& place) {
  if (place.neighbours != 3) return {};
  std::vector<char> close_only = trusted;
  for (const std::size_t m : {k - 1, k + 1}) {
    const std::size_t j = static_cast<std::size_t>(b.stents[m]);
    if (!fits_closely(fits[j], params)) close_only[j] = 0;
  }
  const SpacingPlace one_side = place_between(ctx, fits, b, k, close_only);
  return one_side.known && one_side.neighbours < 3 ? one_side : SpacingPlace{};
}

// Where stent i belongs by its branch neighbours that are trusted (`status` empty) and fit
// closely, and the device's spacing (place_between).
SpacingPlace spacing_place_by_close_neighbours(const DetectionContext& ctx, const DetectionParams& params,
                                               const std::vector<RingFit>& fits, const std::vector<std::string>& status,
                                               std::size_t i) {
  const BranchContext& b = ctx.branches[static_cast<std::size_t>(ctx.stents[i].branch)];
  const auto at = std::find(b.stents.begin(), b.stents.end(), static_cast<int>(i));
  if (at == b.stents.end()) return {};
  std::vector<char> close(fits.size(), 0);
  for (std::size_t j = 0; j < fits.size(); ++j)
    close[j] = j != i && fits[j].fitted && status[j].empty() && fits_closely(fits[j], params);
  return place_between(ctx, fits, b, static_cast<std::size_t>(at - b.stents.begin()), close);
}

// For a main ring refitted where it is: the fitted rings whose wire is not its own — the
// trusted ones and the other branches' (as for the refits between neighbours).
std::vector<char> wire_not_its_own(const DetectionContext& ctx, const std::vector<RingFit>& fits,
                                   const std::vector<std::string>& status) {
  std::vector<char> takes_wire(fits.size(), 0);
  for (std::size_t j = 0; j < fits.size(); ++j) takes_wire[j] = fits[j].fitted && (status[j].empty() || ctx.stents[j].branch != 0);
  return takes_wire;
}

}  // namespace

std::string ring_status(const RingFit& f, const DetectionParams& params) {
  if (!f.reason.empty()) return f.reason;
  if (f.in_view < 0.95)
    return cat("outside the field of view (", fixed(100.0 * (1.0 - f.in_view), 0),
               " % of its fitted ring model is outside the searched band)");
  if (f.on_own_wire < params.min_ring_on_wire)
    return cat("its ring model does not fit the wire: ", fixed(100.0 * f.on_own_wire, 0),
               " % of the fitted model's wire lies on wire no other ring explains, expected >= ",
               fixed(100.0 * params.min_ring_on_wire, 0), " %");
  // Beside its centerline (across a sac) only a close fit is trusted: there the wire of
  // other rings (the legs', a neighbour's) is within reach of a ring placed by a lateral start.
  if (f.off_line_px > f.reach_from_line_px &&
      !fits_closely(f, params))
    return cat("beside its centerline (", fixed(f.off_line_px, 0), " px off it) its ring model does not fit closely: ",
               fixed(f.cost, 2), " px², expected <= ", fixed(params.max_ring_cost_px2, 2), " px²");
  return "";
}


int refuse_off_spacing(const DetectionContext& ctx, const std::vector<RingFit>& fits, const DetectionParams& params,
                       std::vector<std::string>& status) {
  const std::vector<std::string> before = status;
  int refused = 0;
  for (const BranchContext& b : ctx.branches)
    for (std::size_t k = 1; k + 1 < b.stents.size(); ++k) {
      const std::size_t p = static_cast<std::size_t>(b.stents[k - 1]), i = static_cast<std::size_t>(b.stents[k]),
                        q = static_cast<std::size_t>(b.stents[k + 1]);
      if (!fits[i].fitted || !before[i].empty() || !fits[p].fitted || !before[p].empty() || !fits[q].fitted || !before[q].empty()) continue;
      const double s_prev = branch_position_mm(ctx.stents[i]) - branch_position_mm(ctx.stents[p]),
                   s_next = branch_position_mm(ctx.stents[q]) - branch_position_mm(ctx.stents[i]);
      const Vec3 axis = (fits[q].center_mm - fits[p].center_mm).normalized();
      const double gap_prev = (fits[i].center_mm - fits[p].center_mm).dot(axis), gap_next = (fits[q].center_mm - fits[i].center_mm).dot(axis);
      const double shift_mm = 0.5 * ((gap_prev - s_prev) - (gap_next - s_next));
      const bool very_close = ctx.stents[i].branch == 0 && fits[i].cost <= params.very_close_fit_cost_px2;
      const double slack_mm = (fits[i].back_from_its_place || very_close ? 2.0 : 1.0) * params.spacing_slack_mm;
      if (std::abs(shift_mm) <= slack_mm) continue;
      status[i] = cat("its ring model sits ", fixed(shift_mm, 1), " mm along its axis off its place between stents ",
                      b.stents[k - 1], " and ", b.stents[k + 1], " (the device's spacing; expected within ",
                      fixed(slack_mm, 2), " mm)");
      ++refused;
    }
  return refused;
}


int refit_between_neighbours(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params,
                             double near_px, const std::vector<char>& needs_close_fit, std::vector<RingFit>& fits,
                             std::vector<std::string>& status) {
  int rescued = 0;
  std::vector<char> trusted(fits.size(), 0);
  std::vector<int> tried_with(fits.size(), 0);  // trusted neighbours at the last attempt (tried again with more)
  for (std::size_t i = 0; i < fits.size(); ++i) trusted[i] = fits[i].fitted && status[i].empty();
  const std::size_t branches = ctx.branches.size() > 1 ? 1 : ctx.branches.size();
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t bi = 0; bi < branches; ++bi) {
      const BranchContext& b = ctx.branches[bi];
      for (std::size_t k = 0; k < b.stents.size(); ++k) {
        const std::size_t i = static_cast<std::size_t>(b.stents[k]);
        if (trusted[i] || !fits[i].fitted || fits[i].path < 0) continue;
        const RingFit& f = fits[i];
        // Refused for its fit, not for its place (ambiguous chain, field of view).
        if (!f.reason.empty() || f.in_view < 0.95) continue;
        const SpacingPlace place = place_between(ctx, fits, b, k, trusted);
        if (!place.known || place.neighbours <= tried_with[i]) continue;
        tried_with[i] = place.neighbours;
        const bool first_fit_close = fits_closely(f, params);
        // Placed between a close neighbour and a loose one, a refit that fits closely off
        // that place may show the loose neighbour off its own (fenestrated s18: ring 3 at
        // 0.55 px², 5.9 px off, put ring 4's refit at 0.00 px² and on its truth 0.8 mm off
        // the middle): then its place by the close side alone decides, and the loose
        // neighbour faces the spacing check against it next.
        const SpacingPlace close_side = first_fit_close ? SpacingPlace{} : place_by_close_side(ctx, params, fits, b, k, trusted, place);
        // The wire of the trusted rings and of other branches' rings is not its own; a refused
        // neighbour's fit may lie on it (oblique s5: rings 5 and 6 fitted 9–22 px off over ring 4).
        // Under the legs, whose fits are not trusted and lie on its struts as often as on their
        // own, it keeps their wire and must fit closely (bifurcated-20 s8 ring 6: 64–76 % on
        // its own wire without theirs, 0.01 px² and 0.3 px from its truth with it).
        std::vector<char> takes_wire(fits.size(), 0);
        for (std::size_t j = 0; j < fits.size(); ++j) takes_wire[j] = trusted[j] || (ctx.stents[j].branch != ctx.stents[i].branch && !needs_close_fit[i]);
        // On the wire map, then (`refit_on_faint_wire`) on every pixel above the hysteresis'
        // low threshold, connected to a strong one or not, straight or not: low dose loses
        // faint struts from the map, and the line filter strings struts of neighbouring rings
        // seen obliquely into a "line". Noise and clutter are there too, so only a close fit.
        RingFit refit;
        std::string why;
        bool back_on_first = false;
        // Beyond its last trusted neighbour the chain's straight line may miss where the device
        // bends (bifurcated-20 s5 ring 6: 8.7 px across it): a third attempt, on the faint wire,
        // keeps the first fit's offset across the chain and the place along it.
        const Vec3 across = (f.center_mm - place.center_mm) - (f.center_mm - place.center_mm).dot(place.dir) * place.dir;
        const int attempts = place.neighbours < 3 && params.refit_beside_chain ? 3 : 2;
        for (int attempt = 0; attempt < attempts; ++attempt) {
          const bool faint = attempt > 0;
          if (faint && !params.refit_on_faint_wire) break;
          const Vec3 start = attempt == 2 ? Vec3(place.center_mm + across) : place.center_mm;
          refit = refit_ring_at(map, ctx, fits, i, f.path, start, kHold, near_px, takes_wire, faint, params.coned_fits);
          why = refit.fitted ? ring_status(refit, params) : refit.reason;
          const double off_mm = refit.fitted ? (refit.center_mm - place.center_mm).dot(place.dir) : 0.0;
          // A first fit that fitted closely but off its place, and a refit that fits closely
          // too: two places on its wire. Only the refit well inside the slack is trusted
          // (bifurcated-20 s9 ring 4: 0.13 px² 3.2 px proximal, refitted 0.06 px² 0.74 mm
          // off its place, 3.0 px distal of its truth).
          const double slack = first_fit_close ? 0.5 * params.spacing_slack_mm : params.spacing_slack_mm;
          const bool off_close_side = !close_side.known || !fits_closely(refit, params) ||
                                      std::abs((refit.center_mm - close_side.center_mm).dot(close_side.dir)) > slack;
          // Started at its place, the refit came back onto the first fit (within 0.5 px: a
          // ring slid onto part of its struts is 3–6 px off, and its refit from the place
          // stays there): one minimum on its wire, not two places; the place is off — its
          // neighbours' 3D centres are at the centerline's depth, which a graft in a sac is
          // not (oblique s11, s17, s19 ring 3: 0.77–0.93 mm off, refits 0.0–0.2 px from
          // their first fits, on their truth). Twice the slack then (slid rings measured
          // 1.1–1.4 mm off, and their refits left them).
          back_on_first = fits_closely(f, params, params.max_faint_refit_cost_px2) && refit.fitted &&
                          (refit.center_px - f.center_px).norm() <= 0.5 && std::abs(off_mm) <= 2.0 * params.spacing_slack_mm;
          if (why.empty() && std::abs(off_mm) > slack && off_close_side && !back_on_first)
            why = cat("its ring model sits ", fixed(off_mm, 1), " mm along its axis off its place next to its neighbours",
                      first_fit_close ? ", and its first fit elsewhere fitted as closely" : "");
          // Under the legs at most DetectionParams::under_branch_max_ring_cost_px2; on the
          // faint wire alone nearly a close fit (max_faint_refit_cost_px2).
          const double max_cost = needs_close_fit[i] ? params.under_branch_max_ring_cost_px2 : params.max_faint_refit_cost_px2;
          if (why.empty() && (faint || needs_close_fit[i]) && !fits_closely(refit, params, max_cost))
            why = cat("its ring model does not fit closely: ", fixed(refit.cost, 2), " px², expected <= ", fixed(max_cost, 2),
                      " px²");
          log::debug("ring fit: stent ", i, " refitted between its neighbours", faint ? " on the faint wire too" : "",
                     attempt == 2 ? ", at its first fit's offset across the chain" : "",
                     ": cost ", fixed(refit.cost, 2), " px², ", fixed(100.0 * refit.on_own_wire, 0), " % on its own wire, ",
                     fixed(off_mm, 2), " mm off its place, centre (", fixed(refit.center_px.x(), 1), " ",
                     fixed(refit.center_px.y(), 1), ") px", why.empty() ? ": observed" : ": ", why);
          if (why.empty()) break;
        }
        if (!why.empty()) continue;
        refit.back_from_its_place = back_on_first;
        fits[i] = std::move(refit);
        status[i].clear();
        trusted[i] = 1;
        changed = true;
        ++rescued;
      }
    }
  }
  return rescued;
}

int refit_refused_in_place(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params, double near_px,
                           const std::vector<char>& needs_close_fit, std::vector<RingFit>& fits, std::vector<std::string>& status) {
  const std::vector<char> takes_wire = wire_not_its_own(ctx, fits, status);
  int rescued = 0;
  const std::vector<RingFit> before = fits;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const RingFit& f = before[i];
    if (!f.fitted || status[i].empty() || !f.reason.empty() || f.path < 0 || f.in_view < 0.95 || needs_close_fit[i] ||
        (ctx.branches.size() > 1 && ctx.stents[i].branch != 0) || f.on_own_wire >= params.min_ring_on_wire)
      continue;
    RingFit refit = refit_ring_at(map, ctx, before, i, f.path, f.center_mm, kHold, near_px, takes_wire, true, params.coned_fits);
    const bool close = refit.fitted && ring_status(refit, params).empty() && fits_closely(refit, params, params.max_faint_refit_cost_px2);
    const double off_mm = refit.fitted ? (refit.center_mm - f.center_mm).dot(f.axis) : 0.0;
    const bool in_place = std::abs(off_mm) <= 0.5 * params.spacing_slack_mm;
    log::debug("ring fit: stent ", i, " (", fixed(100.0 * f.on_own_wire, 0), " % on its own wire) refitted in place on the faint wire: ",
               fixed(refit.cost, 2), " px², ", fixed(100.0 * refit.on_own_wire, 0), " %, ", fixed(off_mm, 2),
               " mm along its axis from its fit, centre (", fixed(refit.center_px.x(), 1), " ", fixed(refit.center_px.y(), 1), ")",
               close && in_place ? ": taken" : "");
    if (!(close && in_place)) continue;
    fits[i] = std::move(refit);
    status[i].clear();
    ++rescued;
  }
  return rescued;
}

int refit_off_middle(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params, double near_px,
                     const std::vector<char>& needs_close_fit, std::vector<RingFit>& fits, const std::vector<std::string>& status) {
  int moved = 0;
  const std::vector<RingFit> before = fits;  // every ring judged against its neighbours as they stood
  std::vector<char> trusted(fits.size(), 0);
  for (std::size_t i = 0; i < fits.size(); ++i) trusted[i] = fits[i].fitted && status[i].empty();
  // On the wire map, the trusted rings' wire and the other branches' taken away (as for the
  // refits between neighbours) — but its own.
  const BranchContext& b = ctx.branches[0];
  std::vector<char> takes_wire(fits.size(), 0);
  for (std::size_t j = 0; j < fits.size(); ++j) takes_wire[j] = trusted[j] || ctx.stents[j].branch != 0;
  for (std::size_t k = 1; k + 1 < b.stents.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(b.stents[k]);
    if (!trusted[i] || needs_close_fit[i] || before[i].path < 0) continue;
    const SpacingPlace place = place_between(ctx, before, b, k, trusted);
    if (!place.known || place.neighbours != 3) continue;
    const RingFit& f = before[i];
    const double first_off_mm = (f.center_mm - place.center_mm).dot(place.dir);
    if (std::abs(first_off_mm) <= 0.5 * params.spacing_slack_mm) continue;
    takes_wire[i] = 0;
    RingFit refit = refit_ring_at(map, ctx, before, i, f.path, place.center_mm, kHold, near_px, takes_wire, false, params.coned_fits);
    takes_wire[i] = 1;
    const double off_mm = refit.fitted ? (refit.center_mm - place.center_mm).dot(place.dir) : 0.0;
    const bool better = refit.fitted && ring_status(refit, params).empty() && fits_closely(refit, params) && refit.cost < f.cost &&
                        std::abs(off_mm) <= params.spacing_slack_mm;
    log::debug("ring fit: stent ", i, " off the middle of its neighbours (", fixed(first_off_mm, 2), " mm, ", fixed(f.cost, 2),
               " px²) refitted there: ", fixed(refit.cost, 2), " px², ", fixed(100.0 * refit.on_own_wire, 0), " % on its own wire, ",
               fixed(off_mm, 2), " mm off, centre (", fixed(refit.center_px.x(), 1), " ", fixed(refit.center_px.y(), 1), ") px",
               better ? ": taken" : "");
    if (!better) continue;
    fits[i] = std::move(refit);
    ++moved;
  }
  return moved;
}

int tighten_loose_fits(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params, double near_px,
                       std::vector<RingFit>& fits, const std::vector<std::string>& status) {
  const std::vector<char> takes_wire = wire_not_its_own(ctx, fits, status);
  int tightened = 0;
  const std::vector<RingFit> before = fits;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const RingFit& f = before[i];
    if (!f.fitted || !status[i].empty() || f.path < 0 || (ctx.branches.size() > 1 && ctx.stents[i].branch != 0)) continue;
    if (fits_closely(f, params)) continue;  // close already
    RingFit refit = refit_ring_at(map, ctx, before, i, f.path, f.center_mm, kHold, near_px, takes_wire, true, params.coned_fits);
    const bool close = refit.fitted && ring_status(refit, params).empty() && fits_closely(refit, params);
    const double off_mm = refit.fitted ? (refit.center_mm - f.center_mm).dot(f.axis) : 0.0;
    // Where it was: the trusted fit's place along the axis, to within half the slack (two
    // places on its wire, as for the refits).
    bool in_place = std::abs(off_mm) <= 0.5 * params.spacing_slack_mm;
    // Farther off its loose fit, the device's spacing from its close trusted neighbours
    // decides between the two: the refit is taken within half the slack of that place when
    // the loose fit lies beyond the slack (fenestrated s24: the chain's last ring fitted at
    // 0.91 px² 7.5 px off, its refit at 0.00 px² 1.47 mm away, 0.04 mm from its place a
    // spacing on from rings 3 and 4, the loose fit 1.51 mm; fenestrated s3 ring 3's refit at
    // 0.19 px², 7.5 px off, sits 1.47 mm off its place and is not taken).
    if (close && !in_place) {
      const SpacingPlace place = spacing_place_by_close_neighbours(ctx, params, before, status, i);
      if (place.known) {
        const double refit_off_mm = (refit.center_mm - place.center_mm).dot(place.dir),
                     first_off_mm = (f.center_mm - place.center_mm).dot(place.dir);
        log::debug("ring fit: stent ", i, " refitted on the faint wire ", fixed(refit_off_mm, 2), " mm off its place by ",
                   place.neighbours == 3 ? "its neighbours" : "one side", ", its loose fit ", fixed(first_off_mm, 2), " mm");
        in_place = std::abs(refit_off_mm) <= 0.5 * params.spacing_slack_mm && std::abs(first_off_mm) > params.spacing_slack_mm;
      }
    }
    log::debug("ring fit: stent ", i, " (", fixed(f.cost, 2), " px²) refitted on the faint wire: ", fixed(refit.cost, 2), " px², ",
               fixed(100.0 * refit.on_own_wire, 0), " %, ", fixed(off_mm, 2), " mm along its axis from its fit",
               close && in_place ? ": taken" : "");
    if (!(close && in_place)) continue;
    fits[i] = std::move(refit);
    ++tightened;
  }
  return tightened;
}

namespace {

// Stent i's expected markers where its fitted 3D pose puts them, projected (pixels). The
// ring model's scaling of its unloaded wire (ring_fit.cpp) applied to the markers' local
// positions, without its taper and oval.
std::vector<Vec2> markers_of_fit(const DetectionContext& ctx, std::size_t i, const RingFit& f) {
  const ExpectedStent& st = ctx.stents[i];
  const double r_scale = f.radius_mm / (0.5 * st.diameter_mm), h_scale = f.height_mm / st.height_mm;
  const double c = std::cos(f.twist_rad), s = std::sin(f.twist_rad);
  std::vector<Vec2> out;
  out.reserve(st.marker_positions_mm.size());
  for (const Vec3& m : st.marker_positions_mm) {
    const double x = r_scale * (c * m.x() - s * m.y()), y = r_scale * (s * m.x() + c * m.y());
    out.push_back(project_px(ctx.projection, f.center_mm + x * f.e1 + y * f.e2 + h_scale * m.z() * f.axis));
  }
  return out;
}

// The offset (pixels) from the centroid of stent i's markers where its fit puts them to
// the centroid of the blobs around them: the blobs within `reach_px` of the predicted
// markers' circle (their farthest from their centroid), counted in `found`. Needs no twist:
// the fit's twist is known only modulo the wire's period 2π/peaks and its tilt can be off
// (a ring slid onto its neighbour's wire), while markers set around the graft have their
// centroid on its axis either way.
Vec2 marker_offset_of_fit(const DetectionContext& ctx, std::size_t i, const RingFit& f, const std::vector<Vec2>& blobs,
                          double reach_px, int& found) {
  const std::vector<Vec2> predicted = markers_of_fit(ctx, i, f);
  Vec2 centre = Vec2::Zero();
  for (const Vec2& p : predicted) centre += p;
  centre /= static_cast<double>(predicted.size());
  double spread = 0.0;
  for (const Vec2& p : predicted) spread = std::max(spread, (p - centre).norm());
  Vec2 sum = Vec2::Zero();
  found = 0;
  for (const Vec2& b : blobs)
    if ((b - centre).norm() <= spread + reach_px) {
      sum += b;
      ++found;
    }
  return found > 0 ? Vec2(sum / found - centre) : Vec2::Zero();
}

// At least 3 markers whose centroid lies on the stent's axis (within a tenth of its
// radius): then the markers' centroid in the image does not depend on the twist. Not so
// with a fenestration's markers around its hole on one side (fenestrated s3 and s6 ring 0:
// 5 markers, their blobs' centroid 25.8 and 8.0 px off the fit's prediction, the refits
// there not close).
bool markers_around_axis(const ExpectedStent& st) {
  if (st.marker_positions_mm.size() < 3) return false;
  Vec2 c = Vec2::Zero();
  for (const Vec3& m : st.marker_positions_mm) c += m.head<2>();
  return (c / static_cast<double>(st.marker_positions_mm.size())).norm() <= 0.05 * st.diameter_mm;
}

// The 3D shift across the ray through X that moves its projection by `shift_px`: the
// minimum-norm solution of the projection's Jacobian (its null space is the ray).
Vec3 shift_across_ray_mm(const Mat34& P, const Vec3& X, const Vec2& shift_px) {
  Eigen::Matrix<double, 2, 3> J;
  const Vec2 x0 = project_px(P, X);
  for (int k = 0; k < 3; ++k) {
    Vec3 d = Vec3::Zero();
    d[k] = 1e-3;
    J.col(k) = (project_px(P, X + d) - x0) / 1e-3;
  }
  return J.transpose() * (J * J.transpose()).ldlt().solve(shift_px);
}

}  // namespace

int refit_by_markers(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params, double near_px,
                     const std::vector<Vec2>& blobs, std::vector<RingFit>& fits, std::vector<std::string>& status) {
  if (blobs.empty() || ctx.branches.empty()) return 0;
  const std::vector<char> takes_wire = wire_not_its_own(ctx, fits, status);
  const std::vector<RingFit> before = fits;
  int taken = 0;
  for (int index : ctx.branches[0].stents) {
    const std::size_t i = static_cast<std::size_t>(index);
    const RingFit& f = before[i];
    if (!f.fitted || !f.reason.empty() || f.path < 0 || !markers_around_axis(ctx.stents[i])) continue;
    const double reach_px = params.marker_match_mm * f.px_per_mm;
    int matched = 0;
    const Vec2 off = marker_offset_of_fit(ctx, i, f, blobs, 2.0 * reach_px, matched);
    const int expected = static_cast<int>(ctx.stents[i].marker_positions_mm.size());
    if (matched != expected || off.norm() <= 0.5 * reach_px) continue;
    const Vec3 start = f.center_mm + shift_across_ray_mm(ctx.projection, f.center_mm, off);
    RingFit refit = refit_ring_at(map, ctx, before, i, f.path, start, kHold, near_px, takes_wire, false, params.coned_fits);
    int refit_matched = 0;
    const Vec2 refit_off =
        refit.fitted ? marker_offset_of_fit(ctx, i, refit, blobs, 2.0 * reach_px, refit_matched) : Vec2::Zero();
    const bool ok = refit.fitted && ring_status(refit, params).empty() && fits_closely(refit, params) &&
                    refit_matched == expected && refit_off.norm() <= 0.5 * reach_px;
    log::debug("ring fit: stent ", i, ": its ", matched, " markers lie ", fixed(off.norm(), 1), " px off its fit (reach ",
               fixed(reach_px, 1), " px); refitted where they put it: ", fixed(refit.cost, 2), " px², ",
               fixed(100.0 * refit.on_own_wire, 0), " % on its own wire, markers ", fixed(refit_off.norm(), 1),
               " px off, centre (", fixed(refit.center_px.x(), 1), " ", fixed(refit.center_px.y(), 1), ")", ok ? ": taken" : "");
    if (!ok) {
      // A loose fit its markers contradict, where a refit at their place does not hold
      // either, is not passed off as the ring (bifurcated-20 s3 with the limb-sized iliac:
      // ring 0 at 0.32 px², 6.7 px off its markers and 7 px off its truth, measured 8 % wide).
      if (!fits_closely(f, params) && status[i].empty())
        status[i] = cat("its ", matched, " markers lie ", fixed(off.norm(), 1), " px off its loose fit (", fixed(f.cost, 2),
                        " px²; expected within ", fixed(0.5 * reach_px, 1), " px), and refitted where they put it, it does not fit closely");
      continue;
    }
    fits[i] = std::move(refit);
    status[i].clear();
    ++taken;
    // A loose neighbour placed beside the old fit is placed anew from this one by the refits
    // between neighbours (oblique s27 ring 1: 0.64 px², 22.8 px off, beside ring 0's fit).
    const std::vector<int>& chain = ctx.branches[0].stents;
    const auto k = static_cast<std::size_t>(std::find(chain.begin(), chain.end(), index) - chain.begin());
    for (const std::size_t n : {k - 1, k + 1}) {
      if (n >= chain.size()) continue;  // k − 1 wraps for k = 0
      const std::size_t j = static_cast<std::size_t>(chain[n]);
      if (fits[j].fitted && status[j].empty() && !fits_closely(fits[j], params))
        status[j] = cat("it fits only loosely beside stent ", i, ", whose fit its markers moved ", fixed(off.norm(), 1),
                        " px: its place is not checked");
    }
  }
  return taken;
}

std::vector<char> trust_overlapping_close_fits(const DetectionContext& ctx, const DetectionParams& params,
                                               const std::vector<RingFit>& fits, std::vector<std::string>& status) {
  std::vector<char> taken(fits.size(), 0);
  DetectionParams overlapping = params;
  overlapping.min_ring_on_wire = std::min(params.min_ring_on_wire, params.overlap_close_fit_on_own_wire);
  bool any = false;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const RingFit& f = fits[i];
    if (!f.fitted || ctx.stents[i].branch != 0 || status[i].empty() || f.cost > params.overlap_close_fit_cost_px2) continue;
    // Refused by its own status (not its spacing or a neighbour's), and by its own wire alone.
    if (status[i] != ring_status(f, params) || !ring_status(f, overlapping).empty()) continue;
    log::debug("ring fit: stent ", i, " trusted as a close fit over its neighbours: ", fixed(f.cost, 2), " px², ",
               fixed(100.0 * f.on_own_wire, 0), " % on its own wire");
    status[i].clear();
    taken[i] = 1;
    any = true;
  }
  if (any) refuse_off_spacing(ctx, fits, params, status);
  for (std::size_t i = 0; i < fits.size(); ++i)
    if (!status[i].empty()) taken[i] = 0;
  return taken;
}

namespace {

// Of the wire map's pixels in the band a ring's height past the distal apices of `f`'s
// model (as wide as the model), how many lie farther than `near_px` from every fitted
// model, against the wire pixels of the ring's own band (same width).
std::pair<int, int> wire_beyond_last_ring(const WireMap& map, const RingFit& f, const std::vector<RingFit>& fits,
                                          double near_px) {
  const Vec2 a = f.axis_px, n(-a.y(), a.x());
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, w = 0.0;
  for (const Vec2& q : f.curve_px) {
    const Vec2 d = q - f.center_px;
    t0 = std::min(t0, d.dot(a));
    t1 = std::max(t1, d.dot(a));
    w = std::max(w, std::abs(d.dot(n)));
  }
  const double gap = 1.0 + near_px, beyond = t1 + gap + (t1 - t0);
  Eigen::AlignedBox2d box;
  for (const double t : {t0, beyond})
    for (const double s : {-w, w}) box.extend(f.center_px + t * a + s * n);
  int own = 0, unexplained = 0;
  std::vector<const std::vector<Vec2>*> curves;
  for (const RingFit& g : fits)
    if (g.fitted) curves.push_back(&g.curve_px);
  const NearCurves models(std::move(curves), near_px);
  const int u0 = std::max(map.roi_u0, static_cast<int>(std::floor(box.min().x()))),
            u1 = std::min(map.roi_u0 + map.roi_width - 1, static_cast<int>(std::ceil(box.max().x())));
  const int v0 = std::max(map.roi_v0, static_cast<int>(std::floor(box.min().y()))),
            v1 = std::min(map.roi_v0 + map.roi_height - 1, static_cast<int>(std::ceil(box.max().y())));
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      if (!map.wire[static_cast<std::size_t>(u) + static_cast<std::size_t>(map.width) * static_cast<std::size_t>(v)]) continue;
      const Vec2 p(u, v), d = p - f.center_px;
      const double t = d.dot(a);
      if (std::abs(d.dot(n)) > w || t < t0 || t > beyond) continue;
      if (t <= t1) { ++own; continue; }
      if (t < t1 + gap) continue;
      if (!models.within(p, near_px)) ++unexplained;
    }
  return {unexplained, own};
}

}  // namespace

std::vector<std::string> vouch_leg_rings(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params,
                                         double near_px, const std::vector<RingFit>& fits,
                                         const std::vector<std::string>& status,
                                         const std::vector<char>& under_other_branch) {
  std::vector<std::string> why(fits.size());
  for (std::size_t bi = 1; bi < ctx.branches.size(); ++bi) {
    const BranchContext& b = ctx.branches[bi];
    if (b.stents.empty()) continue;
    // Where the device puts the other legs' rings along their branches (their proximal
    // ends start together): this leg's rings beside them lie side by side with them in the
    // aorta, where the fits of either leg's rings may lie on the other's wire.
    double others_end_mm = -std::numeric_limits<double>::infinity();
    for (std::size_t bj = 1; bj < ctx.branches.size(); ++bj)
      if (bj != bi)
        for (const int s : ctx.branches[bj].stents)
          others_end_mm = std::max(others_end_mm, branch_position_mm(ctx.stents[static_cast<std::size_t>(s)]) +
                                                      0.5 * ctx.stents[static_cast<std::size_t>(s)].height_mm);
    auto start_mm = [&](std::size_t i) { return branch_position_mm(ctx.stents[i]) - 0.5 * ctx.stents[i].height_mm; };
    auto sewn_beside = [&](std::size_t i) {
      return others_end_mm - start_mm(i) > params.leg_beside_max_fraction * ctx.stents[i].height_mm;
    };
    // The run from the leg's last ring, and what ended it.
    std::vector<std::size_t> run;
    std::string ended;
    for (std::size_t k = b.stents.size(); k-- > 0;) {
      const std::size_t i = static_cast<std::size_t>(b.stents[k]);
      if (sewn_beside(i)) {
        ended = cat("stent ", i, " is sewn beside the other legs' rings (from ", fixed(start_mm(i), 1),
                    " mm along its leg; theirs reach ", fixed(others_end_mm, 1), " mm)");
        break;
      }
      if (!fits[i].fitted) { ended = cat("stent ", i, " has no ring fit"); break; }
      if (under_other_branch[i]) { ended = cat("the other branches' rings lie over stent ", i, " in projection"); break; }
      if (!status[i].empty()) { ended = cat("stent ", i, "'s fit is not trusted"); break; }
      if (!run.empty()) {
        const std::size_t j = run.back();
        const double sewn = branch_position_mm(ctx.stents[j]) - branch_position_mm(ctx.stents[i]);
        const double found = (fits[j].center_mm - fits[i].center_mm).norm();
        if (std::abs(found - sewn) > params.leg_chain_slack_mm) {
          ended = cat("stents ", i, " and ", j, " are fitted ", fixed(found, 1), " mm apart, sewn ", fixed(sewn, 1), " mm");
          break;
        }
      }
      run.push_back(i);
    }
    std::string refused;
    if (run.size() < static_cast<std::size_t>(params.leg_chain_min_rings))
      refused = cat("its leg's chain of trusted ring fits from the leg's end holds ", run.size(), " ring(s), expected >= ",
                    params.leg_chain_min_rings, " (", ended, ")");
    else {
      const auto [unexplained, own] = wire_beyond_last_ring(map, fits[run.front()], fits, near_px);
      if (unexplained > params.leg_end_unexplained_max * own)
        refused = cat("beyond its leg's last ring fit lie ", unexplained, " wire pixels no ring model explains (",
                      own, " in that ring's own band): its leg's fits may be a ring short of the leg's end");
    }
    for (const int s : b.stents) {
      const std::size_t i = static_cast<std::size_t>(s);
      const bool in_run = std::find(run.begin(), run.end(), i) != run.end();
      // Its own reason first, then its chain's.
      if (sewn_beside(i))
        why[i] = cat("it is sewn beside the other legs' rings (from ", fixed(start_mm(i), 1), " mm along its leg; theirs reach ",
                     fixed(others_end_mm, 1), " mm), where either leg's ring fits may lie on the other's wire");
      else if (!fits[i].fitted)
        why[i] = fits[i].reason.empty() ? std::string("it has no ring fit") : fits[i].reason;
      else if (under_other_branch[i])
        why[i] = "the other branches' rings lie over it in projection";
      else if (!status[i].empty())
        why[i] = status[i];
      else if (!refused.empty())
        why[i] = refused;
      else if (!in_run)
        why[i] = cat("it is not in its leg's chain of trusted ring fits from the leg's end (", ended, ")");
    }
  }
  return why;
}

}  // namespace evar::imaging
