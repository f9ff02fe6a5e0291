#include "imaging/ring_assign.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "imaging/near_distance.hpp"

namespace evar::imaging {

std::vector<std::vector<int>> assign_to_rings(const WireMap& map, const std::vector<RingFit>& rings, double reach_px,
                                              double margin_px, const std::vector<double>& grow_px,
                                              std::vector<std::vector<int>>* ambiguous) {
  const std::size_t n = rings.size();
  std::vector<std::vector<int>> out(n);
  if (ambiguous) ambiguous->assign(n, {});
  // Per wire pixel: nearest and second-nearest ring distances, over the band's box (every
  // wire pixel is inside it; full-image buffers here cost page faults in the next view).
  const int bw = map.roi_width, bh = map.roi_height;
  const std::size_t total = static_cast<std::size_t>(bw) * bh;
  auto local = [&](int u, int v) { return static_cast<std::size_t>(u - map.roi_u0) + static_cast<std::size_t>(bw) * (v - map.roi_v0); };
  auto global = [&](std::size_t l) {
    return static_cast<int>(map.roi_u0 + static_cast<int>(l % bw)) + map.width * (map.roi_v0 + static_cast<int>(l / bw));
  };
  std::vector<float> d1(total, std::numeric_limits<float>::infinity()), d2(total, std::numeric_limits<float>::infinity());
  std::vector<int> r1(total, -1);
  const double max_grow = grow_px.empty() ? 0.0 : *std::max_element(grow_px.begin(), grow_px.end());
  const int pad = static_cast<int>(std::ceil(std::max(reach_px + margin_px, max_grow))) + 2;
  // Distances (sub-pixels) up to the pad are exact, farther ones count as none: an assignment
  // asks only whether a ring is within reach + margin (or the growth) of a pixel, and the
  // second-nearest within the margin of the nearest — beyond both, any distance says no.
  constexpr int kSub = 4;
  const int kCapSub = kSub * pad, kCapSub2 = kCapSub * kCapSub;
  const std::vector<float> sub_distance = exact_distance_values(kCapSub2);  // the transform's floats, as before
  std::vector<std::vector<int>> curve_rows;
  for (std::size_t i = 0; i < n; ++i) {
    const RingFit& f = rings[i];
    if (!f.fitted || f.curve_px.empty()) continue;
    double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
    for (const Vec2& q : f.curve_px) {
      umin = std::min(umin, q.x()); umax = std::max(umax, q.x());
      vmin = std::min(vmin, q.y()); vmax = std::max(vmax, q.y());
    }
    const int u0 = std::max(map.roi_u0, static_cast<int>(std::floor(umin)) - pad);
    const int v0 = std::max(map.roi_v0, static_cast<int>(std::floor(vmin)) - pad);
    const int u1 = std::min(map.roi_u0 + bw - 1, static_cast<int>(std::ceil(umax)) + pad);
    const int v1 = std::min(map.roi_v0 + bh - 1, static_cast<int>(std::ceil(vmax)) + pad);
    if (u1 <= u0 || v1 <= v0) continue;
    // Sub-pixel curve: rasterise at 4× and measure the distance there.
    const int w = (u1 - u0 + 1) * kSub, h = (v1 - v0 + 1) * kSub;
    cv::Mat src(h, w, CV_8U, cv::Scalar(255));
    std::vector<cv::Point> pts;
    pts.reserve(f.curve_px.size());
    for (const Vec2& q : f.curve_px)
      pts.emplace_back(static_cast<int>(std::lround((q.x() - u0 + 0.5) * kSub - 0.5)),
                       static_cast<int>(std::lround((q.y() - v0 + 0.5) * kSub - 0.5)));
    cv::polylines(src, pts, true, cv::Scalar(0), 1, cv::LINE_8);
    // The curve's raster points, row by row (in x order): a wire pixel's distance is that of
    // its sub-pixel centre to the nearest of them, searched outwards row by row from its own
    // until the rows are farther than the nearest found (or than `pad`, beyond which no
    // distance changes an assignment: see the cap below).
    for (auto& r : curve_rows) r.clear();
    curve_rows.resize(static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y) {
      const unsigned char* row = src.ptr<unsigned char>(y);
      for (int x = 0; x < w; ++x)
        if (row[x] == 0) curve_rows[static_cast<std::size_t>(y)].push_back(x);
    }
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        if (!map.wire[static_cast<std::size_t>(u) + static_cast<std::size_t>(map.width) * v]) continue;
        const std::size_t g = local(u, v);
        const int x = (u - u0) * kSub + kSub / 2, y = (v - v0) * kSub + kSub / 2;
        int best2 = kCapSub2 + 1;
        for (int dy = 0; dy * dy < best2; ++dy)
          for (const int yy : {y - dy, y + dy}) {
            if (yy < 0 || yy >= h || (dy == 0 && yy != y)) continue;
            const std::vector<int>& xs = curve_rows[static_cast<std::size_t>(yy)];
            if (xs.empty()) continue;
            const auto it = std::lower_bound(xs.begin(), xs.end(), x);
            int dx = std::numeric_limits<int>::max();
            if (it != xs.end()) dx = *it - x;
            if (it != xs.begin()) dx = std::min(dx, x - *(it - 1));
            if (dx <= kCapSub) best2 = std::min(best2, dy * dy + dx * dx);
          }
        if (best2 > kCapSub2) continue;  // beyond the cap: as far as no ring at all
        const float d = sub_distance[static_cast<std::size_t>(best2)] / kSub;
        if (d < d1[g]) {
          d2[g] = d1[g];
          d1[g] = d;
          r1[g] = static_cast<int>(i);
        } else if (d < d2[g]) {
          d2[g] = d;
        }
      }
  }
  // 0 = free, 1 + i = ring i's, −1 = ambiguous (as near to two rings).
  std::vector<int> label(total, 0);
  std::vector<int> queue;
  for (std::size_t g = 0; g < total; ++g) {
    if (r1[g] < 0 || d1[g] > reach_px) continue;
    if (d2[g] - d1[g] >= margin_px) {
      label[g] = 1 + r1[g];
      queue.push_back(static_cast<int>(g));
    } else {
      label[g] = -1;
      if (ambiguous) (*ambiguous)[static_cast<std::size_t>(r1[g])].push_back(global(g));
    }
  }
  // Where the model is off the ring's real shape (a ring bent or tilted more than the model
  // can), its wire goes on past the reach: follow it along the wire, breadth first, through
  // free pixels nearest to this ring and within `grow_px` of it.
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int g = queue[head];
    const int u = map.roi_u0 + g % bw, v = map.roi_v0 + g / bw;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        const int x = u + du, y = v + dv;
        if ((du == 0 && dv == 0) || x < map.roi_u0 || y < map.roi_v0 || x >= map.roi_u0 + bw || y >= map.roi_v0 + bh) continue;
        const std::size_t q = local(x, y);
        const int ring = label[static_cast<std::size_t>(g)] - 1;
        if (!map.wire[static_cast<std::size_t>(x) + static_cast<std::size_t>(map.width) * y] || label[q] != 0 || r1[q] != ring ||
            d1[q] > (static_cast<std::size_t>(ring) < grow_px.size() ? grow_px[static_cast<std::size_t>(ring)] : 0.0))
          continue;
        label[q] = label[static_cast<std::size_t>(g)];
        queue.push_back(static_cast<int>(q));
      }
  }
  for (std::size_t g = 0; g < total; ++g)
    if (label[g] > 0) out[static_cast<std::size_t>(label[g] - 1)].push_back(global(g));
  return out;
}

}  // namespace evar::imaging
