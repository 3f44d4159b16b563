#include "analysis/cramer_rao.h"

#include <gtest/gtest.h>

#include "test_support/look_at.h"
#include "test_support/paper_target.h"

namespace pbvs {
namespace {

using test::OrbitCamera;
using test::PaperLayout;
using test::PaperPointsO;
using test::TestCamera;

const Pose kX_BO = MakePose(Eigen::AngleAxisd(0.35, Vector3::UnitZ()).toRotationMatrix(),
                            Vector3(0.35, -0.07, 0.015));
const Vector3 kTargetCentre(0.38, -0.05, 0.015);

std::vector<Pose> Orbit(int views, double radius = 0.06) {
  std::vector<Pose> X_BC;
  for (int k = 0; k < views; ++k) {
    X_BC.push_back(OrbitCamera(kTargetCentre, radius, 0.26, 2.0 * M_PI * k / views));
  }
  return X_BC;
}

// The projection of point j with the model perturbed by d_beta and the target pose by delta.
Vector2 Project(const Eigen::VectorXd& d_beta, const Eigen::Matrix<double, 6, 1>& delta,
                const Pose& X_BC, int j) {
  const TargetLayout layout = PaperLayout();
  const Eigen::Matrix3Xd points =
      layout.PointsFromModelVector(layout.ModelVectorFromPoints(PaperPointsO()) + d_beta);
  const Vector3 omega = delta.head<3>();
  const Matrix3 R = omega.norm() > 0
                        ? Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix()
                        : Matrix3::Identity();
  const Pose X_BO = kX_BO * MakePose(R, delta.tail<3>());
  return TestCamera().Project(X_BC.inverse() * X_BO * Vector3(points.col(j)));
}

TEST(CramerRaoTest, ProjectionJacobianMatchesFiniteDifferences) {
  const TargetLayout layout = PaperLayout();
  const int n = layout.num_free();
  const Pose X_BC = Orbit(8)[3];
  constexpr double kStep = 1e-6;
  for (int j = 0; j < layout.num_points(); ++j) {
    const Eigen::MatrixXd J =
        ProjectionJacobian(TestCamera(), layout, PaperPointsO(), kX_BO, X_BC, j);
    ASSERT_EQ(J.rows(), 2);
    ASSERT_EQ(J.cols(), n + 6);
    for (int i = 0; i < n + 6; ++i) {
      Eigen::VectorXd d_beta = Eigen::VectorXd::Zero(n);
      Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
      if (i < n) {
        d_beta[i] = kStep;
      } else {
        delta[i - n] = kStep;
      }
      const Vector2 forward = Project(d_beta, delta, X_BC, j);
      const Vector2 backward = Project(-d_beta, -delta, X_BC, j);
      const Vector2 numeric = (forward - backward) / (2.0 * kStep);
      EXPECT_LT((J.col(i) - numeric).norm(), 1e-4 * std::max(1.0, numeric.norm()))
          << "point " << j << ", unknown " << i;
    }
  }
}

TEST(CramerRaoTest, BoundScalesWithNoiseAndViews) {
  const TargetLayout layout = PaperLayout();
  const std::vector<Pose> views = Orbit(12);
  const CramerRaoBound base =
      ModelCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO, views, 0.5);
  EXPECT_EQ(base.num_views, 12);
  EXPECT_EQ(base.num_measurements, 60);
  EXPECT_EQ(base.model_std.size(), layout.num_free());
  EXPECT_GT(base.model_std.minCoeff(), 0.0);
  // Twice the noise: twice the std. The same views twice: 1/sqrt(2) of the std.
  const CramerRaoBound noisy =
      ModelCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO, views, 1.0);
  EXPECT_TRUE(noisy.model_std.isApprox(2.0 * base.model_std, 1e-9));
  std::vector<Pose> doubled = views;
  doubled.insert(doubled.end(), views.begin(), views.end());
  const CramerRaoBound twice =
      ModelCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO, doubled, 0.5);
  EXPECT_TRUE(twice.model_std.isApprox(base.model_std / std::sqrt(2.0), 1e-9));
  // More parallax, a tighter bound.
  const CramerRaoBound wide =
      ModelCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO, Orbit(12, 0.12), 0.5);
  EXPECT_LT(wide.model_std.norm(), base.model_std.norm());
}

TEST(CramerRaoTest, OneViewCannotDetermineTheModel) {
  // 10 measurements for 15 unknowns (9 model coordinates and the target pose).
  try {
    ModelCramerRaoBound(TestCamera(), PaperLayout(), PaperPointsO(), kX_BO, Orbit(1), 0.5);
    FAIL() << "expected std::domain_error";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
}

TEST(CramerRaoTest, RejectsANonPositivePixelStd) {
  EXPECT_THROW(
      ModelCramerRaoBound(TestCamera(), PaperLayout(), PaperPointsO(), kX_BO, Orbit(4), 0.0),
      std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
