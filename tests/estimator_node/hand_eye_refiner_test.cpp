#include "estimator_node/hand_eye_refiner.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "test_support/config_test_support.h"
#include "test_support/look_at.h"
#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::PaperLayout;
using test::PaperPointsO;
using test::TestCamera;
using test::TestX_EC;

constexpr int64_t kFrameUs = 33333;

const Pose& TrueX_BO() {
  static const Pose X_BO =
      MakePose(RotationFromRpy(Vector3(0.3, 0.0, 0.0)), Vector3(0.35, -0.05, 0.01));
  return X_BO;
}

// The views an excitation that observes X_EC makes (docs/decoupled_ekf.md): the camera on a
// cone about the line of sight whose depth changes by +-4 cm and whose aim point wobbles by
// +-2 cm, turning about its axis, for `frames` frames at 30 Hz; the truth's X_EC renders.
std::vector<View> ExcitingViews(int frames, double pixel_noise, uint64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::normal_distribution<double> noise(0.0, pixel_noise);
  const Vector3 centre = TrueX_BO() * Vector3(PaperPointsO().rowwise().mean());
  std::vector<View> views;
  for (int k = 0; k < frames; ++k) {
    const double t = k / 30.0;
    const double phase = 2.0 * M_PI * t / 4.0;
    const double depth = 0.25 + 0.04 * std::sin(2.0 * M_PI * t / 2.7);
    const Vector3 aim = centre + 0.02 * Vector3(std::cos(2.0 * M_PI * t / 3.3),
                                                std::sin(2.0 * M_PI * t / 5.1), 0.0);
    const Vector3 direction(0.25 * std::cos(phase), 0.2 * std::sin(phase), 1.0);
    const double roll = 0.35 * std::sin(2.0 * M_PI * t / 6.0);
    const Vector3 up(std::cos(roll), std::sin(roll), 0.0);
    const Pose X_BC = test::LookAt(aim + depth * direction.normalized(), aim, up);
    View view;
    view.utime = 1'000'000 + k * kFrameUs;
    view.X_BE = X_BC * TestX_EC().inverse(Eigen::Isometry);
    view.uv_px = test::ProjectPoints(TestCamera(), X_BC.inverse(Eigen::Isometry) * TrueX_BO(),
                                     PaperPointsO());
    for (int i = 0; i < view.uv_px.size(); ++i) view.uv_px.data()[i] += noise(rng);
    view.found = test::AllFound(5);
    views.push_back(view);
  }
  return views;
}

// camera.yaml's X_EC off the truth by 3 mm and 1 deg.
Pose WrongX_EC() {
  return TestX_EC() * MakePose(Eigen::AngleAxisd(M_PI / 180.0, Vector3(1, 1, 0).normalized())
                                   .toRotationMatrix(),
                               Vector3(0.002, -0.002, 0.001));
}

HandEyeRefinerOptions Enabled() {
  HandEyeRefinerOptions options;
  options.enabled = true;
  return options;
}

std::optional<TargetHandEyeRefinement> RefineOver(HandEyeRefiner* refiner, const std::vector<View>& views,
                                            const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                            const Pose& X_EC) {
  for (const View& view : views) refiner->AddView(view);
  return refiner->MaybeRefine(views.back().utime, points_O, X_BO, X_EC);
}

TEST(HandEyeRefinerTest, RecoversXecFromExactViewsOfAnExcitationThatObservesIt) {
  HandEyeRefiner refiner(TestCamera(), PaperLayout(), WrongX_EC(), 0.5, Enabled());
  const std::vector<View> views = ExcitingViews(600, 0.0, 1);
  // Start from a model 1 mm off and the target where the wrong X_EC puts it.
  Eigen::Matrix3Xd start = PaperPointsO();
  start.row(2) += Eigen::RowVectorXd::Constant(5, 0.001);
  const auto refinement = RefineOver(&refiner, views, start, TrueX_BO(), WrongX_EC());
  ASSERT_TRUE(refinement);
  EXPECT_TRUE(refinement->trusted) << refinement->message;
  EXPECT_LT((refinement->X_EC.translation() - TestX_EC().translation()).norm(), 1e-7);
  EXPECT_LT(Eigen::AngleAxisd(refinement->X_EC.linear().transpose() * TestX_EC().linear()).angle(),
            1e-7);
  EXPECT_LT((refinement->points_O - PaperPointsO()).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_NEAR(refinement->rms_px, 0.0, 1e-4);
  EXPECT_LE(refinement->num_views, Enabled().max_views);
  EXPECT_TRUE(test::Contains(refinement->message, "trusted")) << refinement->message;
}

TEST(HandEyeRefinerTest, NoisyViewsLandWithinTheirStd) {
  HandEyeRefiner refiner(TestCamera(), PaperLayout(), WrongX_EC(), 0.5, Enabled());
  const std::vector<View> views = ExcitingViews(600, 0.5, 2);
  const auto refinement =
      RefineOver(&refiner, views, PaperPointsO(), TrueX_BO(), WrongX_EC());
  ASSERT_TRUE(refinement);
  const Vector3 error = TestX_EC().inverse(Eigen::Isometry).linear() *
                        (refinement->X_EC.translation() - TestX_EC().translation());
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(error[i]), 4.0 * refinement->translation_std[i]) << refinement->message;
  }
  EXPECT_NEAR(refinement->rms_px, 0.5, 0.05);
}

TEST(HandEyeRefinerTest, AConeAtConstantDepthIsNotTrusted) {
  // The same cone, no depth change and no wobble: X_EC's axial translation trades with the
  // model's scale, only the prior holds it, and the refinement says so.
  const Vector3 centre = TrueX_BO() * Vector3(PaperPointsO().rowwise().mean());
  std::vector<View> views;
  for (int k = 0; k < 300; ++k) {
    const double phase = 2.0 * M_PI * (k / 30.0) / 4.0;
    const Vector3 direction(0.25 * std::cos(phase), 0.2 * std::sin(phase), 1.0);
    const Pose X_BC = test::LookAt(centre + 0.25 * direction.normalized(), centre, Vector3::UnitX());
    View view;
    view.utime = 1'000'000 + k * kFrameUs;
    view.X_BE = X_BC * TestX_EC().inverse(Eigen::Isometry);
    view.uv_px = test::ProjectPoints(TestCamera(), X_BC.inverse(Eigen::Isometry) * TrueX_BO(),
                                     PaperPointsO());
    view.found = test::AllFound(5);
    views.push_back(view);
  }
  HandEyeRefiner refiner(TestCamera(), PaperLayout(), TestX_EC(), 0.5, Enabled());
  const auto refinement = RefineOver(&refiner, views, PaperPointsO(), TrueX_BO(), TestX_EC());
  ASSERT_TRUE(refinement);
  EXPECT_FALSE(refinement->trusted) << refinement->message;
  EXPECT_TRUE(test::Contains(refinement->message, "not trusted")) << refinement->message;
  // The axial translation is unobserved (NaN: the exact fit's pixels outweigh the prior so
  // far that the rank test sees the gauge), or left at the prior's order.
  EXPECT_FALSE(refinement->translation_std.z() <= 1e-3) << refinement->message;
  EXPECT_TRUE(test::Contains(refinement->message, "X_EC.t_z[C]")) << refinement->message;
}

TEST(HandEyeRefinerTest, TheViewsPoseNoiseWidensTheStd) {
  // The same noisy views, once with exact flange poses and once with each pose known to
  // 0.1 mm and 0.1 mrad (common to the view's points): the reported std must grow, since a
  // view's residuals then move together and are not independent measurements of X_EC.
  const std::vector<View> views = ExcitingViews(600, 0.5, 5);
  Matrix6 pose_noise = Matrix6::Zero();
  pose_noise.diagonal() << 1e-8, 1e-8, 1e-8, 1e-8, 1e-8, 1e-8;
  HandEyeRefiner exact(TestCamera(), PaperLayout(), WrongX_EC(), 0.5, Enabled());
  HandEyeRefiner noisy(TestCamera(), PaperLayout(), WrongX_EC(), 0.5, Enabled());
  for (const View& view : views) {
    exact.AddView(view);
    noisy.AddView(view, pose_noise);
  }
  const auto a = exact.MaybeRefine(views.back().utime, PaperPointsO(), TrueX_BO(), WrongX_EC());
  const auto b = noisy.MaybeRefine(views.back().utime, PaperPointsO(), TrueX_BO(), WrongX_EC());
  ASSERT_TRUE(a && b);
  // The same estimate (the adjustment itself takes the poses as exact), a wider std.
  EXPECT_TRUE(a->X_EC.isApprox(b->X_EC, 1e-12));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(b->translation_std[i], 1.05 * a->translation_std[i]) << i;
    EXPECT_GT(b->rotation_std[i], 1.05 * a->rotation_std[i]) << i;
  }
}

TEST(HandEyeRefinerTest, KeepsAnEvenSpreadOfAtMostMaxViews) {
  HandEyeRefinerOptions options = Enabled();
  options.max_views = 40;
  options.min_views = 10;
  HandEyeRefiner refiner(TestCamera(), PaperLayout(), TestX_EC(), 0.5, options);
  for (const View& view : ExcitingViews(900, 0.0, 3)) refiner.AddView(view);
  EXPECT_LE(refiner.num_views(), 40);
  EXPECT_GE(refiner.num_views(), 20);
  refiner.Clear();
  EXPECT_EQ(refiner.num_views(), 0);
}

TEST(HandEyeRefinerTest, WaitsForViewsAndTheInterval) {
  HandEyeRefiner refiner(TestCamera(), PaperLayout(), TestX_EC(), 0.5, Enabled());
  const std::vector<View> views = ExcitingViews(60, 0.0, 4);  // 2 s: 20 views kept
  for (const View& view : views) refiner.AddView(view);
  EXPECT_FALSE(refiner.MaybeRefine(views.back().utime, PaperPointsO(), TrueX_BO(), TestX_EC()));
  // Disabled: keeps nothing.
  HandEyeRefiner off(TestCamera(), PaperLayout(), TestX_EC(), 0.5, HandEyeRefinerOptions{});
  for (const View& view : views) off.AddView(view);
  EXPECT_EQ(off.num_views(), 0);
}

TEST(HandEyeRefinerTest, InvalidOptionsNameTheField) {
  HandEyeRefinerOptions options = Enabled();
  options.trusted_translation_std = 0.0;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { options.Validate(); }, {"hand_eye.trusted_translation_std: expected a number > 0 m"});
  options = Enabled();
  options.max_views = 5;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); },
                                                      {"hand_eye.max_views"});
  EXPECT_THROW(HandEyeRefiner(TestCamera(), PaperLayout(), TestX_EC(), 0.0, Enabled()),
               std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
