#include "imaging/markers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace evar::imaging {
namespace {

struct Candidate {
  double response;
  double radius_px;
  int u, v;
  bool round = true;  ///< false: round only at the smallest scale, loosely (a pair's weaker half)
};

// Median of the darkness in the annulus [r_in, r_out] around (u, v), the local background
// level under the marker (the graft, a wire passing by).
double annulus_median(const cv::Mat& dark, double cu, double cv_, double r_in, double r_out) {
  std::vector<float> vals;
  const int R = static_cast<int>(std::ceil(r_out));
  for (int dv = -R; dv <= R; ++dv)
    for (int du = -R; du <= R; ++du) {
      const int u = static_cast<int>(std::lround(cu)) + du, v = static_cast<int>(std::lround(cv_)) + dv;
      if (u < 0 || v < 0 || u >= dark.cols || v >= dark.rows) continue;
      const double r = std::hypot(u - cu, v - cv_);
      if (r >= r_in && r <= r_out) vals.push_back(dark.at<float>(v, u));
    }
  if (vals.empty()) return 0.0;
  std::nth_element(vals.begin(), vals.begin() + vals.size() / 2, vals.end());
  return vals[vals.size() / 2];
}

}  // namespace

std::vector<Vec2> detect_markers(const WireMap& map, double px_per_mm, double marker_diameter_mm, int expected,
                                 int max_count, std::vector<Vec2>* stretched, std::vector<BlobShape>* shapes) {
  std::vector<Vec2> out;
  if (stretched) stretched->clear();
  if (shapes) shapes->clear();
  max_count = std::max(max_count, expected);
  if (expected <= 0 || map.roi_width == 0) return out;
  const cv::Rect roi(map.roi_u0, map.roi_v0, map.roi_width, map.roi_height);
  cv::Mat dark(roi.height, roi.width, CV_32F);
  cv::Mat band(roi.height, roi.width, CV_8U);
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const std::size_t g = static_cast<std::size_t>(u + roi.x) + static_cast<std::size_t>(v + roi.y) * map.width;
      dark.at<float>(v, u) = std::max(0.0f, 1.0f - map.normalized[g]);
      band.at<std::uint8_t>(v, u) = map.band[g];
    }

  // Best round response over scales. A disk of radius r has its strongest
  // scale-normalised LoG response at sigma = r/√2.
  const double r0 = 0.5 * marker_diameter_mm * px_per_mm;
  cv::Mat best = cv::Mat::zeros(dark.size(), CV_32F), best_r = cv::Mat::zeros(dark.size(), CV_32F);
  cv::Mat fine = cv::Mat::zeros(dark.size(), CV_32F);  // the smallest scale's blob response
  cv::Mat fine_ratio = cv::Mat::zeros(dark.size(), CV_32F);  // and its eigenvalue ratio
  constexpr double kFine = 0.7;
  // The responses are taken on the darkness less what is wider than a marker (a white
  // top-hat: its opening by a disk of twice the largest scale's radius): a marker on the
  // edge of a dark band (a vertebra's end plate) would otherwise have its Hessian stretched
  // by the band's step and pass as no round blob (fenestrated s21: eigenvalue ratio 0.44).
  // The centroids below stay on the darkness itself.
  cv::Mat blobs;
  const int tophat_px = 2 * static_cast<int>(std::ceil(2.0 * 1.4 * r0)) + 1;
  cv::morphologyEx(dark, blobs, cv::MORPH_TOPHAT, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(tophat_px, tophat_px)));
  for (const double f : {kFine, 1.0, 1.4}) {
    const double r = std::max(1.0, f * r0);
    const double sigma = r / std::sqrt(2.0);
    cv::Mat g, dxx, dyy, dxy;
    cv::GaussianBlur(blobs, g, cv::Size(), sigma);
    cv::Sobel(g, dxx, CV_32F, 2, 0, 3);
    cv::Sobel(g, dyy, CV_32F, 0, 2, 3);
    cv::Sobel(g, dxy, CV_32F, 1, 1, 3);
    const float s2 = static_cast<float>(sigma * sigma);
    for (int v = 0; v < dark.rows; ++v)
      for (int u = 0; u < dark.cols; ++u) {
        // Eigenvalues of -H (both > 0 at the centre of a bright blob of darkness).
        const float a = -dxx.at<float>(v, u), c = -dyy.at<float>(v, u), b = -dxy.at<float>(v, u);
        const float tr = a + c, disc = std::sqrt(0.25f * (a - c) * (a - c) + b * b);
        const float l1 = 0.5f * tr + disc, l2 = 0.5f * tr - disc;
        if (l2 <= 0.0f) continue;
        const float resp = s2 * tr;
        if (f == kFine) {
          fine.at<float>(v, u) = resp;
          fine_ratio.at<float>(v, u) = l2 / l1;
        }
        if (l2 < 0.5f * l1) continue;
        if (resp > best.at<float>(v, u)) {
          best.at<float>(v, u) = resp;
          best_r.at<float>(v, u) = static_cast<float>(r);
        }
      }
  }
  // Maxima are taken on the smallest scale (the largest merges two markers seen nearly
  // overlapping, a rim marker in front of another ~one diameter apart, into one blob) and
  // suppressed over ±r0/2 only, so that such a pair keeps a maximum each; a maximum must be
  // round at some scale and is ranked by its best round response.
  // A maximum round at no scale (ratio < 0.5) is kept, with its fine response, only if
  // its fine-scale ratio is ≥ kPairRatio and a round marker lies within kPairReach · r0
  // (the two disks touch or overlap, blur included): the weaker half of a pair.
  constexpr float kPairRatio = 0.25f;
  constexpr double kPairReach = 2.5;
  cv::Mat dil;
  const int k = 2 * static_cast<int>(std::ceil(0.5 * r0)) + 1;
  cv::dilate(fine, dil, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  std::vector<Candidate> cand;
  for (int v = 0; v < dark.rows; ++v)
    for (int u = 0; u < dark.cols; ++u) {
      const float x = best.at<float>(v, u), y = fine.at<float>(v, u);
      if (y <= 0.0f || y < dil.at<float>(v, u) || !band.at<std::uint8_t>(v, u)) continue;
      if (x > 0.0f) cand.push_back({x, best_r.at<float>(v, u), u, v});
      // Half of an overlapping pair: its neighbour stretches its Hessian at every scale.
      else if (fine_ratio.at<float>(v, u) >= kPairRatio) cand.push_back({y, std::max(1.0, kFine * r0), u, v, false});
    }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.response > b.response; });
  if (cand.empty()) return out;
  // Markers are the most radio-opaque objects: keep candidates within a factor 3 of the
  // median of the `expected` strongest (noise and wire crossings are far weaker).
  const std::size_t top = std::min(cand.size(), static_cast<std::size_t>(expected));
  std::vector<double> tops;
  for (std::size_t i = 0; i < top; ++i) tops.push_back(cand[i].response);
  std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
  const double min_response = tops[tops.size() / 2] / 3.0;

  // Accepted peaks, strongest first; a weaker maximum within one marker radius of an
  // accepted one is the same blob.
  std::vector<const Candidate*> peaks, stretched_peaks;
  for (const Candidate& c : cand) {
    if (static_cast<int>(peaks.size()) >= max_count || c.response < min_response) break;
    bool dup = false, paired = false;
    for (const Candidate* q : peaks) {
      const double d = std::hypot(q->u - c.u, q->v - c.v);
      dup = dup || d < std::max(1.5, r0);
      paired = paired || (q->round && d <= kPairReach * r0);
    }
    if (!dup && (c.round || paired)) peaks.push_back(&c);
    else if (!dup && stretched) stretched_peaks.push_back(&c);
  }
  // A stretched maximum nearer an accepted peak than a marker radius is that peak's blob.
  std::erase_if(stretched_peaks, [&](const Candidate* c) {
    return std::any_of(peaks.begin(), peaks.end(), [&](const Candidate* q) { return std::hypot(q->u - c->u, q->v - c->v) < std::max(1.5, r0); });
  });
  std::vector<std::pair<int, int>> window;  // the centroid's pixels, reused
  // Fills `window` with the pixels within rw of (cu, cvv) (roi pixels) that are not nearer
  // another peak than c; returns the level half-way from the annulus background beyond rw
  // up to the blob's height (its darkest 3 × 3 mean there).
  auto fill_window = [&](const Candidate* c, double cu, double cvv, double rw) {
    const double bg = annulus_median(dark, cu, cvv, rw, rw + std::max(2.0, c->radius_px));
    const int R = static_cast<int>(std::ceil(rw));
    const int iu = static_cast<int>(std::lround(cu)), iv = static_cast<int>(std::lround(cvv));
    window.clear();
    double peak = bg;
    for (int dv = -R; dv <= R; ++dv)
      for (int du = -R; du <= R; ++du) {
        const int u = iu + du, v = iv + dv;
        if (u < 1 || v < 1 || u + 1 >= dark.cols || v + 1 >= dark.rows) continue;
        const double d2 = (u - cu) * (u - cu) + (v - cvv) * (v - cvv);
        if (d2 > rw * rw) continue;
        bool other = false;
        for (const Candidate* q : peaks)
          other = other || (q != c && (u - q->u) * (u - q->u) + (v - q->v) * (v - q->v) <
                                          (u - c->u) * (u - c->u) + (v - c->v) * (v - c->v));
        if (other) continue;
        double mean3 = 0.0;
        for (int a = -1; a <= 1; ++a)
          for (int b = -1; b <= 1; ++b) mean3 += dark.at<float>(v + a, u + b);
        peak = std::max(peak, mean3 / 9.0);
        window.push_back({u, v});
      }
    return bg + 0.5 * (peak - bg);
  };
  auto centre_of = [&](const Candidate* c) -> Vec2 {
    // Sub-pixel centre: darkness-weighted centroid above half the blob's height over the
    // annulus background (its upper half, the disk's own symmetric core), twice (the
    // second pass re-centres the window on the first estimate). Above the background alone,
    // the window's share of a dark band behind the marker (a vertebra's end plate) or of a
    // wire passing by weighed as much as the disk's rim and pulled the centre towards them
    // (fenestrated s7: 1.18 px off). The blob's height is its darkest 3 × 3 mean (one noisy
    // pixel does not set it). Pixels nearer to another peak belong to that marker
    // (overlapping blobs are split at the bisector).
    double cu = c->u, cvv = c->v;
    for (int pass = 0; pass < 2; ++pass) {
      const double level = fill_window(c, cu, cvv, 1.5 * c->radius_px);
      double sw = 0.0, su = 0.0, sv = 0.0;
      for (const auto& [u, v] : window) {
        const double w = std::max(0.0, dark.at<float>(v, u) - level);
        sw += w;
        su += w * u;
        sv += w * v;
      }
      if (sw <= 0.0) break;
      cu = su / sw;
      cvv = sv / sw;
    }
    return {cu + roi.x, cvv + roi.y};
  };
  // The blob's shape over 2.5 marker radii, above half its height (a wire passing by is
  // fainter than that), pixels nearer another peak left to it.
  auto shape_of = [&](const Candidate* c, const Vec2& centre) {
    BlobShape b;
    const double level = fill_window(c, centre.x() - roi.x, centre.y() - roi.y, 2.5 * c->radius_px);
    double sw = 0.0;
    Vec2 m = Vec2::Zero();
    Eigen::Matrix2d mm = Eigen::Matrix2d::Zero();
    for (const auto& [u, v] : window) {
      const double w = std::max(0.0, dark.at<float>(v, u) - level);
      const Vec2 p(u, v);
      sw += w;
      m += w * p;
      mm += w * p * p.transpose();
    }
    if (sw <= 0.0) {
      b.centroid_px = centre;
      return b;
    }
    m /= sw;
    b.centroid_px = m + Vec2(roi.x, roi.y);
    b.covariance_px2 = mm / sw - m * m.transpose();
    return b;
  };
  for (const Candidate* c : peaks) {
    out.push_back(centre_of(c));
    if (shapes) shapes->push_back(shape_of(c, out.back()));
  }
  if (stretched)
    for (const Candidate* c : stretched_peaks) stretched->push_back(centre_of(c));
  return out;
}

std::vector<Vec2> predict_markers(const MarkerModel& m, double twist_rad, int hand, int tilt_sense) {
  const Vec2 n(-m.axis_px.y(), m.axis_px.x());
  const double st = m.sin_tilt, ct = std::sqrt(std::max(0.0, 1.0 - st * st));
  const double scale = m.px_per_mm * m.deployed_radius_mm / m.radius_mm;
  std::vector<Vec2> out;
  out.reserve(m.local_mm.size());
  for (const Vec3& q : m.local_mm) {
    const double rho = std::hypot(q.x(), q.y()) * scale;
    const double ang = hand * std::atan2(q.y(), q.x()) + twist_rad;
    out.push_back(m.barycenter_px + rho * std::cos(ang) * n +
                  (q.z() * m.px_per_mm * ct - tilt_sense * rho * st * std::sin(ang)) * m.axis_px);
  }
  return out;
}

namespace {

// Two markers of one stent may share a blob only this close on the graft (mm): a
// fenestration's rim markers are 4.2–6 mm apart (6 mm fenestration), a ring's markers a
// quarter turn or more apart ≥ 14 mm (a 20 mm graft).
constexpr double kMaxSharedBlobSeparationMm = 10.0;

// Least-squares 2D similarity x -> s·R·x + t taking `from` onto `to` (Umeyama), its
// rotation, scale and shift clamped to the given bounds (the pose's error budget).
std::vector<Vec2> fit_similarity(const std::vector<Vec2>& from, const std::vector<Vec2>& to, const std::vector<Vec2>& apply,
                                 double max_shift_px) {
  Vec2 mf = Vec2::Zero(), mt = Vec2::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) { mf += from[i]; mt += to[i]; }
  mf /= static_cast<double>(from.size());
  mt /= static_cast<double>(to.size());
  double sxx = 0.0, sxy = 0.0, var = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Vec2 a = from[i] - mf, b = to[i] - mt;
    sxx += a.dot(b);
    sxy += a.x() * b.y() - a.y() * b.x();
    var += a.squaredNorm();
  }
  const double angle = std::clamp(std::atan2(sxy, sxx), -5.0 * M_PI / 180.0, 5.0 * M_PI / 180.0);
  const double scale = var > 0.0 ? std::clamp(std::hypot(sxx, sxy) / var, 0.9, 1.1) : 1.0;
  Vec2 shift = mt - mf;
  if (shift.norm() > max_shift_px) shift *= max_shift_px / shift.norm();
  const double c = std::cos(angle), s = std::sin(angle);
  std::vector<Vec2> out;
  for (const Vec2& p : apply) {
    const Vec2 a = p - mf;
    out.push_back(mf + shift + scale * Vec2(c * a.x() - s * a.y(), s * a.x() + c * a.y()));
  }
  return out;
}

}  // namespace

std::vector<AssignedMarker> assign_markers(const std::vector<Vec2>& blobs, const std::vector<MarkerModel>& models,
                                           double match_mm, double marker_diameter_px, std::vector<double>* pose_offset_px,
                                           const std::vector<Vec2>* stretched, const std::vector<BlobShape>* shapes) {
  if (pose_offset_px) pose_offset_px->assign(models.size(), std::numeric_limits<double>::quiet_NaN());
  struct Pair {
    double d;
    int blob, model, marker;
  };
  std::vector<Pair> pairs;
  std::vector<int> near;
  std::vector<std::vector<Vec2>> predicted(models.size());
  auto nearest = [&](const Vec2& p, double* d) {
    int best = -1;
    *d = std::numeric_limits<double>::infinity();
    for (int b : near) {
      const double e = (blobs[static_cast<std::size_t>(b)] - p).norm();
      if (e < *d) { *d = e; best = b; }
    }
    return best;
  };
  for (std::size_t k = 0; k < models.size(); ++k) {
    const MarkerModel& m = models[k];
    if (m.local_mm.empty()) continue;
    const double reach = match_mm * m.px_per_mm, loose = 2.0 * reach;
    // Blobs that any pose could explain: within the stent's extent plus the reach.
    const double extent = m.deployed_radius_mm * m.px_per_mm + 0.5 * m.height_mm * m.px_per_mm + loose;
    near.clear();
    for (std::size_t b = 0; b < blobs.size(); ++b)
      if ((blobs[b] - m.barycenter_px).norm() <= extent) near.push_back(static_cast<int>(b));
    if (near.empty()) continue;
    auto set_cost = [&](const std::vector<Vec2>& at) {
      double c = 0.0, d = 0.0;
      for (const Vec2& p : at) {
        nearest(p, &d);
        c += std::min(d * d, loose * loose);
      }
      return c;
    };
    auto cost = [&](double twist, int hand, int sense) { return set_cost(predict_markers(m, twist, hand, sense)); };
    double best = std::numeric_limits<double>::infinity(), best_twist = 0.0;
    int best_hand = 1, best_sense = 1;
    const int senses = m.sin_tilt > 1e-6 ? 2 : 1;  // untilted: both senses are the same
    for (int hand : {1, -1})
      for (int si = 0; si < senses; ++si)
        for (int deg = 0; deg < 360; ++deg) {
          const double c = cost(deg * M_PI / 180.0, hand, si == 0 ? 1 : -1);
          if (c < best) { best = c; best_twist = deg * M_PI / 180.0; best_hand = hand; best_sense = si == 0 ? 1 : -1; }
        }
    const double coarse = best_twist;
    for (int step = -10; step <= 10; ++step) {
      const double t = coarse + step * 0.1 * M_PI / 180.0, c = cost(t, best_hand, best_sense);
      if (c < best) { best = c; best_twist = t; }
    }
    std::vector<Vec2> pred = predict_markers(m, best_twist, best_hand, best_sense);
    // Blobs within 2r of the predictions, and the pose offset they show.
    auto matched = [&](const std::vector<Vec2>& at, std::vector<Vec2>& from, std::vector<Vec2>& to) {
      from.clear();
      to.clear();
      for (const Vec2& p : at) {
        double d = 0.0;
        const int b = nearest(p, &d);
        if (b >= 0 && d <= loose) { from.push_back(p); to.push_back(blobs[static_cast<std::size_t>(b)]); }
      }
    };
    std::vector<Vec2> from, to;
    matched(pred, from, to);
    // The offset is the weak-perspective pose's, searched over every twist: a ring fit on the
    // wrong part of its wire shows it there (oblique s27 ring 0: 9.0 px), where the fit's own
    // pose may put every marker beyond 2r (no offset at all).
    if (pose_offset_px && !from.empty()) {
      Vec2 mean = Vec2::Zero();
      for (std::size_t q = 0; q < from.size(); ++q) mean += to[q] - from[q];
      (*pose_offset_px)[k] = mean.norm() / static_cast<double>(from.size());
    }
    // Which blob is which marker: the fitted ring's own pose where given (full perspective,
    // its twist known up to the ring's symmetry), the best of its candidates.
    if (!m.candidates_px.empty()) {
      double best_set = std::numeric_limits<double>::infinity();
      for (const std::vector<Vec2>& set : m.candidates_px)
        if (const double c = set_cost(set); c < best_set) { best_set = c; pred = set; }
      matched(pred, from, to);
    }
    if (from.size() >= 3) pred = fit_similarity(from, to, pred, reach);
    for (std::size_t j = 0; j < pred.size(); ++j)
      for (int b : near) {
        const double d = (blobs[static_cast<std::size_t>(b)] - pred[j]).norm();
        if (d <= reach) pairs.push_back({d, b, static_cast<int>(k), static_cast<int>(j)});
      }
    predicted[k] = std::move(pred);
  }
  // Nearest first, each blob and each expected marker once.
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<int> owner_model(blobs.size(), -1), owner_marker(blobs.size(), -1);
  std::vector<std::vector<char>> taken(models.size());
  for (std::size_t k = 0; k < models.size(); ++k) taken[k].assign(models[k].local_mm.size(), 0);
  for (const Pair& p : pairs) {
    char& t = taken[static_cast<std::size_t>(p.model)][static_cast<std::size_t>(p.marker)];
    if (owner_model[static_cast<std::size_t>(p.blob)] >= 0 || t) continue;
    owner_model[static_cast<std::size_t>(p.blob)] = p.model;
    owner_marker[static_cast<std::size_t>(p.blob)] = p.marker;
    t = 1;
  }
  std::vector<AssignedMarker> out;
  for (std::size_t b = 0; b < blobs.size(); ++b)
    if (owner_model[b] >= 0)
      out.push_back({models[static_cast<std::size_t>(owner_model[b])].stent, owner_marker[b], blobs[b], static_cast<int>(b)});
  // Two markers of one stent predicted closer than a marker diameter overlap into one blob
  // (a fenestration seen edge-on): the one left without a blob shares its neighbour's, and
  // both are placed at the blob's centroid ± half their predicted separation (the
  // prediction's own error is common to both; the centroid of two equal overlapping disks
  // is their midpoint). Gold markers are always seen, so a marker with no blob of its own
  // next to such a neighbour is in that blob.
  for (const Pair& p : pairs) {
    const std::size_t k = static_cast<std::size_t>(p.model), j = static_cast<std::size_t>(p.marker);
    if (taken[k][j] || owner_model[static_cast<std::size_t>(p.blob)] != p.model) continue;
    const std::size_t i = static_cast<std::size_t>(owner_marker[static_cast<std::size_t>(p.blob)]);
    Vec2 half = 0.5 * (predicted[k][j] - predicted[k][i]);
    if (2.0 * half.norm() >= marker_diameter_px) continue;
    // Only markers near each other on the graft (a fenestration's rim): two far apart meet
    // in projection only where the ring is seen edge-on, and there the pose's tilt error
    // parts them by their separation times that error — more than a marker (low-dose s44
    // ring 0, markers 1 and 3 opposite on the ring: predicted 3.2 px apart, 6.1 px in truth;
    // the one without a blob was put 2.6 px off its truth, on no marker).
    const std::vector<Vec3>& local = models[k].local_mm;
    if (i < local.size() && j < local.size() && (local[j] - local[i]).norm() > kMaxSharedBlobSeparationMm) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const AssignedMarker& a) { return a.blob == p.blob; });
    if (it == out.end() || it->position_px != blobs[static_cast<std::size_t>(p.blob)]) continue;  // shared already
    Vec2 centre = blobs[static_cast<std::size_t>(p.blob)];
    if (shapes && static_cast<std::size_t>(p.blob) < shapes->size() && half.norm() > 0.0) {
      // Two equal disks ±d/2 apart: the variance along their line exceeds the one across by d²/4.
      const BlobShape& b = (*shapes)[static_cast<std::size_t>(p.blob)];
      const Vec2 along = half.normalized(), across(-along.y(), along.x());
      const double excess = along.dot(b.covariance_px2 * along) - across.dot(b.covariance_px2 * across);
      centre = b.centroid_px;
      if (excess > 0.0) half = std::sqrt(excess) * along;
    }
    it->position_px = centre - half;
    out.push_back({models[k].stent, static_cast<int>(j), centre + half, p.blob});
    taken[k][j] = 1;
  }
  // A marker whose stent's other markers fix its place, with no round blob there: a
  // stretched maximum near its prediction (bifurcated-20 s28 ring 0's fourth marker, at a
  // strut's end under a vertebra's end plate: eigenvalue ratio 0.43–0.50).
  if (stretched && !stretched->empty()) {
    std::vector<char> used(stretched->size(), 0);
    for (std::size_t k = 0; k < models.size(); ++k) {
      if (predicted[k].empty() || std::count(taken[k].begin(), taken[k].end(), 1) < 3) continue;
      const double reach = match_mm * models[k].px_per_mm;
      for (std::size_t j = 0; j < predicted[k].size(); ++j) {
        if (taken[k][j]) continue;
        int best = -1;
        double best_d = 0.5 * reach;
        for (std::size_t b = 0; b < stretched->size(); ++b)
          if (const double d = ((*stretched)[b] - predicted[k][j]).norm(); !used[b] && d <= best_d) {
            best_d = d;
            best = static_cast<int>(b);
          }
        if (best < 0) continue;
        used[static_cast<std::size_t>(best)] = 1;
        taken[k][j] = 1;
        out.push_back({models[k].stent, static_cast<int>(j), (*stretched)[static_cast<std::size_t>(best)], -1});
      }
    }
  }
  return out;
}

}  // namespace evar::imaging
