#include "experiment/random_scene.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "target/target_frame.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

TEST(RandomTargetTest, IsAValidTargetInTheFrameItsFeaturesDefine) {
  RandomTargetOptions options;
  std::mt19937_64 rng(7);
  std::set<int> counts;
  for (int draw = 0; draw < 200; ++draw) {
    const TargetConfig target = RandomTarget(options, &rng);
    const int p = static_cast<int>(target.labels.size());
    counts.insert(p);
    ASSERT_GE(p, options.min_features);
    ASSERT_LE(p, options.max_features);
    ASSERT_EQ(target.points_O.cols(), p);
    // The frame (paper Fig. 2): origin at 0, axis on +x, plane feature on +y in z = 0; the
    // frame its own points define is the identity.
    const TargetLayout layout = target.layout();
    const TargetFrame frame = EstablishTargetFrame(layout, target.points_O);
    ASSERT_LT((frame.points_O - target.points_O).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(target.points_O(0, layout.axis_index()), 0.0);
    EXPECT_GT(target.points_O(1, layout.plane_index()), 0.0);
    // Heights within the bounds; dot sizes distinct and within theirs.
    EXPECT_GE(target.points_O.row(2).minCoeff(), -options.min_depth - 1e-12);
    EXPECT_LE(target.points_O.row(2).maxCoeff(), options.max_height + 1e-12);
    std::set<double> sizes(target.dot_diameters.begin(), target.dot_diameters.end());
    EXPECT_EQ(static_cast<int>(sizes.size()), p);
    EXPECT_GE(*sizes.begin(), options.min_dot_diameter - 1e-12);
    EXPECT_LE(*sizes.rbegin(), options.max_dot_diameter + 1e-12);
    // Plates apart (1.5 dot diameters, as the camera sim's), seen along z_O.
    for (int i = 0; i < p; ++i) {
      for (int j = i + 1; j < p; ++j) {
        const Eigen::Vector2d d =
            (target.points_O.col(i).head<2>() - target.points_O.col(j).head<2>()).cwiseAbs();
        const double needed =
            0.75 * (target.dot_diameters[i] + target.dot_diameters[j]) + options.dot_clearance;
        EXPECT_TRUE(d.x() >= needed - 1e-12 || d.y() >= needed - 1e-12) << i << ", " << j;
      }
    }
  }
  EXPECT_EQ(counts.size(), 5u);  // every p in [4, 8] drawn
}

TEST(RandomTargetTest, TheSameSeedGivesTheSameTargetAndBadOptionsAreRefused) {
  std::mt19937_64 a(3), b(3);
  const TargetConfig first = RandomTarget(RandomTargetOptions(), &a);
  const TargetConfig second = RandomTarget(RandomTargetOptions(), &b);
  EXPECT_TRUE(first.points_O == second.points_O);
  EXPECT_EQ(first.dot_diameters, second.dot_diameters);
  RandomTargetOptions bad;
  bad.max_features = 2;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { RandomTarget(bad, &a); },
                                                      {"max_features", ">= min_features"});
}

TEST(ViewFootprintTest, IsTheImageCornersOnThePlane) {
  CameraIntrinsics k;  // 640 x 480, 800 px, principal point at the centre
  // Looking straight down from 0.4 m above the plane z = 0.1, image u along x_B.
  const Pose X_BC = MakePose(Vector3(1.0, -1.0, -1.0).asDiagonal(), Vector3(0.3, 0.2, 0.5));
  const Eigen::Vector4d box = ViewFootprint(k, X_BC, 0.1);
  EXPECT_NEAR(box[0], 0.3 - 0.4 * 320.0 / 800.0, 1e-12);
  EXPECT_NEAR(box[1], 0.3 + 0.4 * 319.0 / 800.0, 1e-12);
  EXPECT_NEAR(box[3] - box[2], 0.4 * 479.0 / 800.0, 1e-12);
  test::ExpectThrowWithMessage<std::domain_error>([&] { ViewFootprint(k, X_BC, 0.6); },
                                                  {"does not reach"});
}

TEST(DesiredPoseAboveTest, CentresTheTargetAndFillsTheAskedShare) {
  TargetConfig target;
  target.labels = {1, 2, 3, 4};
  target.points_O.resize(3, 4);
  target.points_O << 0.0, 0.06, 0.01, 0.03,  //
      0.0, 0.0, 0.04, 0.02,                  //
      0.0, 0.0, 0.0, 0.02;
  target.origin_label = 1;
  target.axis_label = 2;
  target.plane_label = 3;
  CameraIntrinsics k;
  const Pose X_EC = MakePose(Eigen::AngleAxisd(M_PI / 2, Vector3::UnitZ()).toRotationMatrix(),
                             Vector3(0.0, 0.045, 0.03));
  const Pose X_CO = X_EC.inverse() * DesiredPoseAbove(target, k, X_EC, 0.5);
  const PinholeCamera camera(k);
  Eigen::Vector2d low(1e9, 1e9), high(-1e9, -1e9);
  for (int j = 0; j < 4; ++j) {
    const Vector2 uv = camera.Project(X_CO * Vector3(target.points_O.col(j)));
    low = low.cwiseMin(uv);
    high = high.cwiseMax(uv);
  }
  // Inside the central half of the image, touching its bound on at least one side.
  EXPECT_GE(low.x(), 160.0 - 1e-9);
  EXPECT_LE(high.x(), 480.0 + 1e-9);
  EXPECT_GE(low.y(), 120.0 - 1e-9);
  EXPECT_LE(high.y(), 360.0 + 1e-9);
  const double slack = std::min({low.x() - 160.0, 480.0 - high.x(), low.y() - 120.0,
                                 360.0 - high.y()});
  EXPECT_LT(slack, 1e-6);
  // Looking straight down on it, the target's x along the image's u.
  EXPECT_LT((X_CO.linear() - Matrix3(Vector3(1.0, -1.0, -1.0).asDiagonal())).norm(), 1e-12);
  // The centroid on the optical axis.
  const Vector3 centroid_C = X_CO * Vector3(target.points_O.rowwise().mean());
  EXPECT_LT(centroid_C.head<2>().norm(), 1e-12);
}

}  // namespace
}  // namespace pbvs
