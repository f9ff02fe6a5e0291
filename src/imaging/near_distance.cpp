#include "imaging/near_distance.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace evar::imaging {

// Read off OpenCV's exact transform of one zero pixel.
std::vector<float> exact_distance_values(int max_n) {
  const int c = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(max_n)))), size = 2 * c + 3;
  cv::Mat src(size, size, CV_8U, cv::Scalar(255)), dst;
  src.at<unsigned char>(c + 1, c + 1) = 0;
  cv::distanceTransform(src, dst, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<float> t(static_cast<std::size_t>(max_n) + 1);
  for (std::size_t n = 0; n < t.size(); ++n) t[n] = std::sqrt(static_cast<float>(n));  // n not a sum of two squares: never looked up
  for (int dy = -c; dy <= c; ++dy)
    for (int dx = -c; dx <= c; ++dx)
      if (dx * dx + dy * dy <= max_n) t[static_cast<std::size_t>(dx * dx + dy * dy)] = dst.at<float>(c + 1 + dy, c + 1 + dx);
  return t;
}

const std::vector<float>& near_distance_values() {
  static const std::vector<float> table = exact_distance_values(kNearDistancePx * kNearDistancePx);
  return table;
}

}  // namespace evar::imaging
