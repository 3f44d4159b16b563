#include "sim/camera/gl_projection.h"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "image_test_support.h"

namespace pbvs {
namespace {

// Window pixel k (GL y up) has its sample point at k + 0.5; image pixel i (centre at
// u = i + kPixelCentre) is the window block [s i, s i + s), whose middle is s (i + 0.5).
TEST(PinholeProjectionMatrixTest, MapsProjectedPixelsToTheirSupersampledWindowBlocks) {
  const CameraIntrinsics k = test::OddIntrinsics();
  const PinholeCamera camera(k);
  const Eigen::Matrix4d P = PinholeProjectionMatrix(k, 0.01, 10.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2), depth(0.05, 2.0);
  for (int supersampling : {1, 2, 3, 5}) {
    for (int i = 0; i < 100; ++i) {
      const Vector3 p_C(lateral(rng), lateral(rng), depth(rng));
      const Vector2 uv = camera.Project(p_C);
      const Eigen::Vector2d window = WindowFromCamera(P, k, supersampling, p_C);
      EXPECT_NEAR(window.x(), supersampling * (uv.x() - kPixelCentre + 0.5), 1e-9);
      EXPECT_NEAR(window.y(), supersampling * (uv.y() - kPixelCentre + 0.5), 1e-9);
    }
  }
}

// The bus convention (image_feature_t.lcm): pixel (0, 0) is centred on (0, 0), so it spans
// [-0.5, 0.5) x [-0.5, 0.5).
TEST(PinholeProjectionMatrixTest, PixelCentresFollowTheBusConvention) {
  EXPECT_DOUBLE_EQ(kPixelCentre, 0.0);
  const CameraIntrinsics k = test::OddIntrinsics();
  const Eigen::Matrix4d P = PinholeProjectionMatrix(k, 0.01, 10.0);
  // A point projecting to u = v = -0.5 sits on the image's top-left corner: window (0, 0).
  const Vector3 corner_C = PinholeCamera(k).Ray(Vector2(-0.5, -0.5)) * 0.5;
  EXPECT_TRUE(WindowFromCamera(P, k, 3, corner_C).isZero(1e-9));
  // The centre of pixel (0, 0) is the centre of its first 3 x 3 window block.
  const Vector3 centre_C = PinholeCamera(k).Ray(Vector2(0.0, 0.0)) * 0.5;
  EXPECT_TRUE(WindowFromCamera(P, k, 3, centre_C).isApprox(Eigen::Vector2d(1.5, 1.5), 1e-9));
}

TEST(PinholeProjectionMatrixTest, DepthRunsFromMinusOneAtNearToPlusOneAtFar) {
  const Eigen::Matrix4d P = PinholeProjectionMatrix(test::OddIntrinsics(), 0.02, 5.0);
  const auto ndc_z = [&](double z) {
    const Eigen::Vector4d clip = P * Eigen::Vector4d(0.01, -0.02, z, 1.0);
    return clip.z() / clip.w();
  };
  EXPECT_NEAR(ndc_z(0.02), -1.0, 1e-12);
  EXPECT_NEAR(ndc_z(5.0), 1.0, 1e-12);
  EXPECT_LT(ndc_z(0.3), ndc_z(0.31));  // GL_LESS keeps the nearer surface
}

TEST(PinholeProjectionMatrixTest, RejectsBadClipPlanes) {
  EXPECT_THROW(PinholeProjectionMatrix(test::OddIntrinsics(), 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(PinholeProjectionMatrix(test::OddIntrinsics(), 1.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
