#include "estimation/core/model_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "estimation/core/model_ekf.h"
#include "test_support/look_at.h"
#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::PaperLayout;
using test::PaperPointsO;
using test::TestCamera;

// A camera 0.25 m above the paper target, looking at it from the side.
Pose TestX_CO() {
  const Pose X_OC = test::LookAt(Vector3(0.1, -0.12, 0.2), Vector3(0.03, 0.015, 0.0));
  return X_OC.inverse();
}

TEST(ModelProjectionTest, JacobianMatchesCentralDifferences) {
  const TargetLayout layout = PaperLayout();
  const PinholeCamera camera = TestCamera();
  const Pose X_CO = TestX_CO();
  const Eigen::VectorXd beta = layout.ModelVectorFromPoints(PaperPointsO());
  // All features in model order, and a subset out of order (rows follow `indices`).
  for (const std::vector<int>& indices :
       {std::vector<int>{0, 1, 2, 3, 4}, std::vector<int>{3, 1, 4}}) {
    const auto h = [&](const Eigen::VectorXd& b) {
      const Eigen::Matrix3Xd points = layout.PointsFromModelVector(b);
      Eigen::VectorXd uv(2 * indices.size());
      for (size_t k = 0; k < indices.size(); ++k) {
        uv.segment<2>(2 * k) = camera.Project(X_CO * points.col(indices[k]));
      }
      return uv;
    };
    const Eigen::MatrixXd H =
        ModelProjectionJacobian(camera, layout, X_CO, layout.PointsFromModelVector(beta), indices);
    const Eigen::MatrixXd H_numeric = test::NumericalJacobian(h, beta, 1e-6);
    ASSERT_EQ(H.rows(), 2 * static_cast<int>(indices.size()));
    ASSERT_EQ(H.cols(), layout.num_free());
    EXPECT_LT((H - H_numeric).cwiseAbs().maxCoeff(), 1e-4 * H.cwiseAbs().maxCoeff());
  }
  // The origin feature has no free coordinate: its rows are zero.
  const Eigen::MatrixXd H_origin =
      ModelProjectionJacobian(camera, layout, X_CO, PaperPointsO(), {layout.origin_index()});
  EXPECT_EQ(H_origin.cwiseAbs().maxCoeff(), 0.0);
}

TEST(ModelProjectionTest, WrongPointCountThrows) {
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [] {
        ModelProjectionJacobian(TestCamera(), PaperLayout(), TestX_CO(), PaperPointsO().leftCols(4),
                                {0});
      },
      {"expected 5 points", "received 4"});
}

TEST(ModelProjectionTest, UsableFeaturesNeedAFlagFinitePixelsAndPositiveDepth) {
  const Pose X_CO = TestX_CO();
  Eigen::Matrix3Xd points = PaperPointsO();
  Eigen::Matrix2Xd uv = test::ProjectPoints(TestCamera(), X_CO, points);
  std::vector<bool> found = test::AllFound(5);
  EXPECT_EQ(UsableFeatures(uv, found, X_CO, points), (std::vector<int>{0, 1, 2, 3, 4}));
  found[1] = false;
  uv(1, 2) = std::numeric_limits<double>::quiet_NaN();
  // Point 4 moved behind the camera.
  points.col(3) = X_CO.inverse() * Vector3(0.0, 0.0, -0.1);
  EXPECT_EQ(UsableFeatures(uv, found, X_CO, points), (std::vector<int>{0, 4}));
}

TEST(ModelProjectionTest, PointCovariancesAgreeWithTheModelEkf) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd A(9, 9);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
  const Eigen::MatrixXd P = A * A.transpose() + Eigen::MatrixXd::Identity(9, 9);
  ModelEkf model_ekf(layout, ModelEkfOptions());
  model_ekf.Initialize(layout.ModelVectorFromPoints(PaperPointsO()), P);
  const std::vector<Matrix3> expected = model_ekf.point_covariances();
  const std::vector<Matrix3> covariances = PointCovariancesOf(layout, P);
  ASSERT_EQ(covariances.size(), expected.size());
  for (size_t j = 0; j < expected.size(); ++j) EXPECT_EQ(covariances[j], expected[j]);
  EXPECT_THROW(PointCovariancesOf(layout, Eigen::MatrixXd::Identity(8, 8)), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
