#include "analysis/hand_eye_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analysis/cramer_rao.h"
#include "test_support/config_test_support.h"
#include "test_support/look_at.h"
#include "test_support/paper_target.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ErrorOf;
using test::PaperLayout;
using test::PaperPointsO;
using test::TestCamera;

const Pose kX_BO = MakePose(Eigen::AngleAxisd(0.35, Vector3::UnitZ()).toRotationMatrix(),
                            Vector3(0.35, -0.07, 0.015));
const Vector3 kCentre_B(0.38, -0.05, 0.015);

// camera.yaml's X_EC: rpy_deg [90, 0, 0] (R_EC = Rz(90 deg)), translation [0, 0.045, 0.03] m.
Pose ConfigX_EC() {
  return MakePose(Eigen::AngleAxisd(M_PI / 2.0, Vector3::UnitZ()).toRotationMatrix(),
                  Vector3(0.0, 0.045, 0.03));
}

// X * exp(delta), delta = [omega; t]: the retraction the Jacobian's columns differentiate.
Pose Perturbed(const Pose& X, const Vector6& delta) {
  const Vector3 omega = delta.head<3>();
  const Matrix3 R = omega.norm() > 0.0
                        ? Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix()
                        : Matrix3::Identity();
  return X * MakePose(R, delta.tail<3>());
}

// Flange poses of cameras orbiting the centre, with a roll that changes from view to view.
std::vector<Pose> OrbitX_BE(int views) {
  std::vector<Pose> X_BE;
  for (int k = 0; k < views; ++k) {
    const double phase = 2.0 * M_PI * k / views;
    const Pose X_BC = test::OrbitCamera(kCentre_B, 0.07 + 0.02 * std::sin(3.0 * phase),
                                        0.22 + 0.03 * std::cos(2.0 * phase), phase) *
                      MakePose(Eigen::AngleAxisd(0.3 * std::sin(phase), Vector3::UnitZ())
                                   .toRotationMatrix(),
                               Vector3::Zero());
    X_BE.push_back(X_BC * ConfigX_EC().inverse());
  }
  return X_BE;
}

TEST(HandEyeBoundTest, ProjectionJacobianMatchesFiniteDifferences) {
  const TargetLayout layout = PaperLayout();
  const int n = layout.num_free();
  const Pose X_BE = OrbitX_BE(8)[3];
  const Pose X_BC = X_BE * ConfigX_EC();
  const Eigen::VectorXd beta = layout.ModelVectorFromPoints(PaperPointsO());
  // The projection with every unknown perturbed by x (the order of hand_eye_bound.h).
  auto project = [&](const Eigen::VectorXd& x, int j) {
    const Eigen::Matrix3Xd points = layout.PointsFromModelVector(beta + x.head(n));
    const Pose X_BO = Perturbed(kX_BO, x.segment<6>(n));
    const Pose X_EC = Perturbed(ConfigX_EC(), x.tail<6>());
    return TestCamera().Project((X_BE * X_EC).inverse() * X_BO * Vector3(points.col(j)));
  };
  constexpr double kStep = 1e-6;
  for (int j = 0; j < layout.num_points(); ++j) {
    const Eigen::MatrixXd J =
        HandEyeProjectionJacobian(TestCamera(), layout, PaperPointsO(), kX_BO, X_BC, j);
    ASSERT_EQ(J.rows(), 2);
    ASSERT_EQ(J.cols(), n + 12);
    // The first columns are the model-only bound's.
    EXPECT_TRUE(J.leftCols(n + 6).isApprox(
        ProjectionJacobian(TestCamera(), layout, PaperPointsO(), kX_BO, X_BC, j)));
    for (int i = 0; i < n + 12; ++i) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n + 12);
      x[i] = kStep;
      const Vector2 numeric = (project(x, j) - project(-x, j)) / (2.0 * kStep);
      EXPECT_LT((J.col(i) - numeric).norm(), 1e-5 * std::max(1.0, numeric.norm()))
          << "point " << j << ", unknown " << HandEyeUnknownNames(layout)[i];
    }
  }
}

TEST(HandEyeBoundTest, PriorResidualAndJacobianMatchFiniteDifferences) {
  HandEyePrior prior;
  prior.X_EC = ConfigX_EC();
  prior.rotation_std = Vector3::Constant(0.02);
  prior.translation_std = Vector3(0.005, 0.005, std::numeric_limits<double>::infinity());
  EXPECT_LT(HandEyePriorResidual(prior, prior.X_EC, nullptr).norm(), 1e-15);
  // The residual inverts the retraction: X_EC = prior * exp(e).
  Vector6 delta;
  delta << 0.3, -0.5, 0.2, 0.01, -0.02, 0.03;
  const Pose X_EC = Perturbed(prior.X_EC, delta);
  Matrix6 J;
  const Vector6 e = HandEyePriorResidual(prior, X_EC, &J);
  EXPECT_LT((e - delta).norm(), 1e-12);
  constexpr double kStep = 1e-6;
  for (int i = 0; i < 6; ++i) {
    Vector6 d = Vector6::Zero();
    d[i] = kStep;
    const Vector6 numeric = (HandEyePriorResidual(prior, Perturbed(X_EC, d), nullptr) -
                             HandEyePriorResidual(prior, Perturbed(X_EC, -d), nullptr)) /
                            (2.0 * kStep);
    EXPECT_LT((J.col(i) - numeric).norm(), 1e-8) << "column " << i;
  }
  // An infinite std weighs nothing.
  const Vector6 w = prior.Weights();
  EXPECT_DOUBLE_EQ(w[0], 1.0 / (0.02 * 0.02));
  EXPECT_DOUBLE_EQ(w[3], 1.0 / (0.005 * 0.005));
  EXPECT_EQ(w[5], 0.0);
}

TEST(HandEyeBoundTest, AnalysisReportsTheNullDirectionReadably) {
  // Three unknowns in different units, the third blind except as the sum of the first two.
  Eigen::MatrixXd A(3, 3);
  A << 1.0, 0.0, 1.0,  //
      0.0, 1e3, 1.0,   // the second in units a thousand times larger
      2.0, -1e3, 1.0;  // twice the first row less the second: rank 2
  const Eigen::MatrixXd H = A.transpose() * A;
  // A * [1; 1e-3; -1] = 0.
  const InformationAnalysis analysis = AnalyseInformation(H, {"a", "b", "c"});
  EXPECT_EQ(analysis.num_unknowns, 3);
  EXPECT_EQ(analysis.rank, 2);
  EXPECT_FALSE(analysis.full_rank());
  EXPECT_EQ(analysis.covariance.size(), 0);
  ASSERT_EQ(analysis.null_directions.size(), 1u);
  const NullDirection& d = analysis.null_directions[0];
  EXPECT_LT((H * d.direction).norm(), 1e-9 * H.norm() * d.direction.norm());
  EXPECT_DOUBLE_EQ(d.direction[d.pivot], 1.0);
  const Vector3 expected = Vector3(1.0, 1e-3, -1.0) / Vector3(1.0, 1e-3, -1.0)[d.pivot];
  EXPECT_LT((d.direction - expected).norm(), 1e-9);
  EXPECT_TRUE(Contains(d.description, "a ")) << d.description;
  EXPECT_TRUE(Contains(d.description, "c ")) << d.description;
  EXPECT_LT(analysis.relative_eigenvalues[0], 1e-12);
  // Full rank: the inverse.
  const Eigen::MatrixXd full = H + Eigen::MatrixXd::Identity(3, 3);
  const InformationAnalysis inverse = AnalyseInformation(full, {"a", "b", "c"});
  EXPECT_TRUE(inverse.full_rank());
  EXPECT_TRUE(inverse.null_directions.empty());
  EXPECT_TRUE((inverse.covariance * full).isApprox(Eigen::MatrixXd::Identity(3, 3), 1e-9));
}

TEST(HandEyeBoundTest, AnalysisOfAnUnobservedUnknownAndBadInput) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 2);
  H(0, 0) = 4.0;
  const InformationAnalysis analysis = AnalyseInformation(H, {"seen", "unseen"});
  EXPECT_EQ(analysis.rank, 1);
  ASSERT_EQ(analysis.null_directions.size(), 1u);
  EXPECT_EQ(analysis.null_directions[0].pivot, 1);
  EXPECT_EQ(analysis.null_directions[0].description, "unseen +1");
  EXPECT_EQ(AnalyseInformation(Eigen::MatrixXd::Zero(2, 2), {"a", "b"}).rank, 0);
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { AnalyseInformation(H, {"a"}); }),
                       "received 2 x 2 and 1 names"));
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] {
                         AnalyseInformation(H, {"a", "b"}, 0.0);
                       }),
                       "rank_tolerance: expected a number in (0, 1), received 0"));
}

TEST(HandEyeBoundTest, RichViewsObserveEverythingAndTheBoundScales) {
  const TargetLayout layout = PaperLayout();
  const std::vector<Pose> X_BE = OrbitX_BE(24);
  HandEyeBoundOptions options;
  const HandEyeBound bound = HandEyeCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO,
                                                   ConfigX_EC(), X_BE, options);
  EXPECT_EQ(bound.num_views, 24);
  EXPECT_EQ(bound.num_measurements, 120);
  EXPECT_EQ(bound.analysis.num_unknowns, 21);
  ASSERT_TRUE(bound.analysis.full_rank()) << bound.analysis.relative_eigenvalues.transpose();
  EXPECT_EQ(bound.model_std.size(), 9);
  EXPECT_GT(bound.X_EC_translation_std.minCoeff(), 0.0);
  EXPECT_GT(bound.X_EC_rotation_std.minCoeff(), 0.0);
  // X_EC free: the model can only be worse known than with X_EC given.
  const CramerRaoBound fixed = ModelCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO,
                                                   [&] {
                                                     std::vector<Pose> X_BC;
                                                     for (const Pose& X : X_BE)
                                                       X_BC.push_back(X * ConfigX_EC());
                                                     return X_BC;
                                                   }(),
                                                   0.5);
  EXPECT_TRUE((bound.model_std.array() >= fixed.model_std.array() * (1.0 - 1e-9)).all());
  // Twice the noise, twice the std.
  options.pixel_std = 1.0;
  const HandEyeBound noisy = HandEyeCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO,
                                                   ConfigX_EC(), X_BE, options);
  EXPECT_TRUE(noisy.X_EC_translation_std.isApprox(2.0 * bound.X_EC_translation_std, 1e-9));
  EXPECT_TRUE(noisy.X_EC_rotation_std.isApprox(2.0 * bound.X_EC_rotation_std, 1e-9));
  // A tight prior on X_EC: its std tends to the prior's.
  options.pixel_std = 0.5;
  options.hand_eye_prior = HandEyePrior{ConfigX_EC(), Vector3::Constant(1e-7), Vector3::Constant(1e-7)};
  const HandEyeBound held = HandEyeCramerRaoBound(TestCamera(), layout, PaperPointsO(), kX_BO,
                                                  ConfigX_EC(), X_BE, options);
  EXPECT_LT(held.X_EC_translation_std.maxCoeff(), 1e-7);
  EXPECT_LT((held.model_std - fixed.model_std).norm(), 1e-3 * fixed.model_std.norm());
}

TEST(HandEyeBoundTest, SingularInformationIsReportedNotThrown) {
  // One view: 10 measurements for 21 unknowns.
  const HandEyeBound bound = HandEyeCramerRaoBound(TestCamera(), PaperLayout(), PaperPointsO(),
                                                   kX_BO, ConfigX_EC(), OrbitX_BE(1));
  EXPECT_EQ(bound.analysis.rank, 10);
  EXPECT_EQ(bound.analysis.null_directions.size(), 11u);
  EXPECT_EQ(bound.model_std.size(), 0);
  EXPECT_TRUE(std::isnan(bound.X_EC_translation_std.x()));
  // No view at all.
  EXPECT_EQ(HandEyeCramerRaoBound(TestCamera(), PaperLayout(), PaperPointsO(), kX_BO,
                                  ConfigX_EC(), {})
                .analysis.rank,
            0);
}

TEST(HandEyeBoundTest, OptionsNameTheField) {
  const TargetLayout layout = PaperLayout();
  auto error = [&](const HandEyeBoundOptions& options) {
    return ErrorOf<std::invalid_argument>([&] { options.Validate(layout.num_points()); });
  };
  HandEyeBoundOptions options;
  options.pixel_std = 0.0;
  EXPECT_TRUE(Contains(error(options),
                       "hand-eye bound options: pixel_std: expected a finite number > 0 px, "
                       "received 0"));
  options = {};
  options.known_distances.push_back({0, 0, 1e-4});
  EXPECT_TRUE(Contains(error(options), "known_distances[0].point_b: expected a point index in "
                                       "[0, 5) other than point_a, received 0"));
  options.known_distances[0] = {0, 4, 0.0};
  EXPECT_TRUE(Contains(error(options), "known_distances[0].std: expected a finite std > 0 m"));
  options = {};
  options.hand_eye_prior = HandEyePrior{};
  options.hand_eye_prior->rotation_std = Vector3::Constant(0.01);
  EXPECT_TRUE(Contains(error(options), "hand_eye_prior.translation_std[0]: expected a std in "
                                       "(0, +inf] m, received 0"));
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] {
                         HandEyeCramerRaoBound(TestCamera(), layout, PaperPointsO().leftCols(4),
                                               kX_BO, ConfigX_EC(), OrbitX_BE(4));
                       }),
                       "points_O: expected 5 finite points, received 4"));
}

}  // namespace
}  // namespace pbvs
