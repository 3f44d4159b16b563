#include "estimation/init/rough_estimator.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::PaperLayout;
using test::PlanarPaperPointsO;
using test::ProjectPoints;
using test::TestCamera;
using test::TestX_EC;

Matrix3 RotationAboutZ(double angle) {
  return Eigen::AngleAxisd(angle, Vector3::UnitZ()).toRotationMatrix();
}

// A camera whose optical axis is normal to the target plane, the plane at `depth`, the
// target origin at (x0, y0) off the axis, rolled by `roll` about the axis. `z_along_axis`:
// z_O along +z_C (else along -z_C).
Pose FrontoParallelX_CO(double roll, bool z_along_axis, double depth, double x0, double y0) {
  const Matrix3 flip =
      z_along_axis ? Matrix3::Identity() : Matrix3(Vector3(1, -1, -1).asDiagonal());
  return MakePose(RotationAboutZ(roll) * flip, Vector3(x0, y0, depth));
}

TEST(RoughEstimatorTest, ExactForAFrontoParallelPlanarTargetInBothHandednesses) {
  const PinholeCamera camera = TestCamera();
  const TargetLayout layout = PaperLayout();
  const Pose X_EC = TestX_EC();
  const Eigen::Matrix3Xd points_O = PlanarPaperPointsO();
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> roll(-M_PI, M_PI), offset(-0.02, 0.02),
      depth(0.2, 0.4);
  for (const bool z_along_axis : {true, false}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double h = depth(rng);
      const Pose X_CO = FrontoParallelX_CO(roll(rng), z_along_axis, h, offset(rng), offset(rng));
      const Eigen::Matrix2Xd uv = ProjectPoints(camera, X_CO, points_O);
      const RoughEstimate estimate = EstimateRough(camera, layout, uv, X_EC, h);
      const Pose X_EO = X_EC * X_CO;
      EXPECT_LT((estimate.points_O - points_O).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((estimate.X_EO.matrix() - X_EO.matrix()).cwiseAbs().maxCoeff(), 1e-8)
          << "z_O along " << (z_along_axis ? "+" : "-") << "z_C, trial " << trial;
      EXPECT_LT((PoseFromVector(estimate.W_EO).matrix() - X_EO.matrix()).norm(), 1e-8);
      EXPECT_LT(estimate.reprojection_rms_px, 1e-6);
      EXPECT_EQ(estimate.depth, h);
      EXPECT_TRUE((estimate.points_O.row(2).array() == 0.0).all());
    }
  }
}

TEST(RoughEstimatorTest, RollAtTheEndOfTheSearchInterval) {
  // Rolls of -180 and +179.7 deg sit at the ends of the exhaustive grid.
  const PinholeCamera camera = TestCamera();
  const Pose X_EC = TestX_EC();
  for (const double roll_deg : {-180.0, 179.7, 179.99}) {
    const Pose X_CO = FrontoParallelX_CO(roll_deg * M_PI / 180.0, true, 0.3, 0.01, -0.01);
    const RoughEstimate estimate = EstimateRough(
        camera, PaperLayout(), ProjectPoints(camera, X_CO, PlanarPaperPointsO()), X_EC, 0.3);
    EXPECT_LT(test::RotationError(estimate.X_EO, X_EC * X_CO), 1e-8) << roll_deg;
  }
}

TEST(RoughEstimatorTest, WithoutRefinementTheRollIsWithinHalfAStep) {
  const PinholeCamera camera = TestCamera();
  const Pose X_EC = TestX_EC();
  const Pose X_CO = FrontoParallelX_CO(0.4321, false, 0.25, 0.0, 0.01);
  RoughEstimatorOptions options;
  options.refine_roll = false;
  const RoughEstimate estimate =
      EstimateRough(camera, PaperLayout(), ProjectPoints(camera, X_CO, PlanarPaperPointsO()),
                    X_EC, 0.25, options);
  const double error = test::RotationError(estimate.X_EO, X_EC * X_CO);
  EXPECT_LE(error, 0.5 * M_PI / 180.0 + 1e-12);
  EXPECT_GT(error, 1e-4);  // 0.4321 rad is not on the 1 deg grid
  EXPECT_GT(estimate.reprojection_rms_px, 0.01);
  // The model does not depend on the roll search.
  EXPECT_LT((estimate.points_O - PlanarPaperPointsO()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(RoughEstimatorTest, WrongDepthScalesTheModel) {
  // Eq. (10): d_ij is proportional to h.
  const PinholeCamera camera = TestCamera();
  const Pose X_CO = FrontoParallelX_CO(0.3, true, 0.3, 0.0, 0.0);
  const RoughEstimate estimate =
      EstimateRough(camera, PaperLayout(), ProjectPoints(camera, X_CO, PlanarPaperPointsO()),
                    TestX_EC(), 0.36);
  EXPECT_LT((estimate.points_O - 1.2 * PlanarPaperPointsO()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(TablePlaneDepthTest, ComputedByHand) {
  // Looking straight down from 0.4 m at a table at 0.1 m.
  const Matrix3 R_down = Vector3(1, -1, -1).asDiagonal();
  EXPECT_NEAR(TablePlaneDepth(MakePose(R_down, Vector3(0.2, -0.1, 0.4)), 0.1), 0.3, 1e-15);
  // Tilted by 30 deg about x_C: the axis is longer by 1/cos(30 deg).
  const Matrix3 R_tilted = R_down * Eigen::AngleAxisd(M_PI / 6, Vector3::UnitX()).matrix();
  EXPECT_NEAR(TablePlaneDepth(MakePose(R_tilted, Vector3(0.0, 0.0, 0.5)), 0.0),
              0.5 / std::cos(M_PI / 6), 1e-14);
  // A roll about the optical axis changes nothing.
  const Matrix3 R_rolled = R_down * RotationAboutZ(1.0);
  EXPECT_NEAR(TablePlaneDepth(MakePose(R_rolled, Vector3(0.0, 0.0, 0.5)), -0.05), 0.55,
              1e-15);
}

TEST(TablePlaneDepthTest, CameraNotLookingAtThePlaneThrows) {
  const Matrix3 R_down = Vector3(1, -1, -1).asDiagonal();
  // Looking up from above the table.
  ExpectThrowWithMessage<std::domain_error>(
      [] { TablePlaneDepth(MakePose(Matrix3::Identity(), Vector3(0, 0, 0.4)), 0.0); },
      {"expected the optical axis to point at the table plane"});
  // Looking down from below the table.
  EXPECT_THROW(TablePlaneDepth(MakePose(R_down, Vector3(0, 0, -0.1)), 0.0), std::domain_error);
  // Looking horizontally.
  const Matrix3 R_level = Eigen::AngleAxisd(M_PI / 2, Vector3::UnitX()).matrix();
  EXPECT_THROW(TablePlaneDepth(MakePose(R_level, Vector3(0, 0, 0.4)), 0.0), std::domain_error);
}

TEST(RoughEstimatorTest, BadInputThrows) {
  const PinholeCamera camera = TestCamera();
  const TargetLayout layout = PaperLayout();
  const Pose X_CO = FrontoParallelX_CO(0.0, true, 0.3, 0.0, 0.0);
  const Eigen::Matrix2Xd uv = ProjectPoints(camera, X_CO, PlanarPaperPointsO());
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { EstimateRough(camera, layout, uv.leftCols(4), TestX_EC(), 0.3); },
      {"expected 5", "received 4"});
  Eigen::Matrix2Xd with_nan = uv;
  with_nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(EstimateRough(camera, layout, with_nan, TestX_EC(), 0.3), std::invalid_argument);
  ExpectThrowWithMessage<std::domain_error>(
      [&] { EstimateRough(camera, layout, uv, TestX_EC(), -0.3); }, {"expected a plane depth"});
  RoughEstimatorOptions options;
  options.roll_step_deg = 0.0;
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { EstimateRough(camera, layout, uv, TestX_EC(), 0.3, options); }, {"roll_step_deg"});
}

TEST(RoughEstimatorTest, CoincidentFrameFeaturesInTheImageThrowDomainError) {
  const PinholeCamera camera = TestCamera();
  Eigen::Matrix2Xd uv =
      ProjectPoints(camera, FrontoParallelX_CO(0.0, true, 0.3, 0.0, 0.0), PlanarPaperPointsO());
  uv.col(0) = uv.col(4);  // feature 1 on feature 5
  EXPECT_THROW(EstimateRough(camera, PaperLayout(), uv, TestX_EC(), 0.3), std::domain_error);
}

}  // namespace
}  // namespace pbvs
