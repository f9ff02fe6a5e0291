#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "imaging/near_distance.hpp"

namespace evar::imaging {
namespace {

// The ring fit's chamfer reads these distances; they replaced OpenCV's exact transform and
// must be its floats bit for bit within the bound (the fits on the 240 phantom cases came out
// the same), and the bound itself beyond.
void expect_matches_opencv(const cv::Mat& wire) {
  cv::Mat src = wire.clone();
  src.setTo(255, wire == 0);
  src.setTo(0, wire != 0);
  cv::Mat exact;
  cv::distanceTransform(src, exact, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<float> near;
  near_distances(wire.cols, wire.rows, [&](int x, int y) { return wire.at<unsigned char>(y, x) != 0; }, near);
  ASSERT_EQ(near.size(), static_cast<std::size_t>(wire.cols * wire.rows));
  int mismatches = 0;
  for (int y = 0; y < wire.rows; ++y)
    for (int x = 0; x < wire.cols; ++x) {
      const float e = exact.at<float>(y, x), n = near[static_cast<std::size_t>(y * wire.cols + x)];
      if (e <= kNearDistancePx ? n != e : n != static_cast<float>(kNearDistancePx)) ++mismatches;
    }
  EXPECT_EQ(mismatches, 0);
}

TEST(NearDistances, AreOpenCVsExactTransformWithinTheBoundAndTheBoundBeyond) {
  std::mt19937 rng(7);
  for (const double density : {0.002, 0.02, 0.2}) {
    cv::Mat wire(83, 131, CV_8U, cv::Scalar(0));
    std::bernoulli_distribution on(density);
    for (int y = 0; y < wire.rows; ++y)
      for (int x = 0; x < wire.cols; ++x) wire.at<unsigned char>(y, x) = on(rng) ? 1 : 0;
    SCOPED_TRACE(density);
    expect_matches_opencv(wire);
  }
}

TEST(NearDistances, FollowAWireCurveAndLeaveAnEmptyImageAtTheBound) {
  cv::Mat wire(120, 90, CV_8U, cv::Scalar(0));
  cv::ellipse(wire, cv::Point(45, 60), cv::Size(30, 18), 20.0, 0.0, 360.0, cv::Scalar(1), 2);
  expect_matches_opencv(wire);
  std::vector<float> near;
  near_distances(40, 30, [](int, int) { return false; }, near);
  for (float d : near) EXPECT_EQ(d, static_cast<float>(kNearDistancePx));
}

TEST(NearDistances, OfOnePixelAreItsEuclideanDistance) {
  std::vector<float> near;
  near_distances(41, 41, [](int x, int y) { return x == 20 && y == 20; }, near);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) {
      const double r = std::hypot(x - 20, y - 20);
      const float d = near[static_cast<std::size_t>(y * 41 + x)];
      if (r <= kNearDistancePx) EXPECT_NEAR(d, r, 1e-5) << x << " " << y;
      else EXPECT_EQ(d, static_cast<float>(kNearDistancePx));
    }
}

}  // namespace
}  // namespace evar::imaging
