#include "imaging/near_distance.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace evar::imaging {

// Read off OpenCV's exact transform of one zero pixel, once: the ring fit's distances were
// that transform's values before near_distances replaced it, and stay the same floats.
const std::array<float, kNearDistancePx * kNearDistancePx + 1>& near_distance_values() {
  static const auto table = [] {
    constexpr int kC = kNearDistancePx, kSize = 2 * kC + 3;
    cv::Mat src(kSize, kSize, CV_8U, cv::Scalar(255)), dst;
    src.at<unsigned char>(kC + 1, kC + 1) = 0;
    cv::distanceTransform(src, dst, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    std::array<float, kNearDistancePx * kNearDistancePx + 1> t{};
    for (std::size_t n = 0; n < t.size(); ++n) t[n] = std::sqrt(static_cast<float>(n));  // n not a sum of two squares: never looked up
    for (int dy = -kC; dy <= kC; ++dy)
      for (int dx = -kC; dx <= kC; ++dx)
        if (dx * dx + dy * dy <= kC * kC) t[static_cast<std::size_t>(dx * dx + dy * dy)] = dst.at<float>(kC + 1 + dy, kC + 1 + dx);
    return t;
  }();
  return table;
}

}  // namespace evar::imaging
