// The hand-eye observability study as tests (docs/decoupled_ekf.md, "Hand-eye
// observability"): the paper's 5 points and the camera as shipped (config/target.yaml,
// config/camera.yaml), 0.5 px, 30 Hz.

#include "analysis/hand_eye_observability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "config/camera_config.h"
#include "config/target_config.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ErrorOf;

constexpr double kDeg = M_PI / 180.0;

struct Shipped {
  TargetConfig target = LoadTargetConfig(test::SourceConfigDir() + "/target.yaml");
  CameraConfig camera = LoadCameraConfig(test::SourceConfigDir() + "/camera.yaml");
  TargetLayout layout = target.layout();
  PinholeCamera pinhole{camera.intrinsics};
  Pose X_BO = StudyTargetPose();
  Vector3 centre_B = X_BO * Vector3(target.points_O.rowwise().mean());
  Vector3 axis_B = Vector3::UnitZ();

  HandEyeBound Bound(const HandEyeExcitationOptions& excitation, int frames,
                     const HandEyeBoundOptions& options = {}) const {
    const std::vector<Pose> X_BE =
        FlangePoses(ExcitationCameraPoses(excitation, centre_B, axis_B, frames), camera.X_EC);
    return HandEyeCramerRaoBound(pinhole, layout, target.points_O, X_BO, camera.X_EC, X_BE,
                                 options);
  }
  // The scale gauge of a camera kept at `distance` from the aim point and aimed at it: X_EC
  // moved by s along z_C brings every camera s closer; the scene scaled about the aim point
  // by (distance - s) / distance looks the same. Per unit s: beta_O by -beta_O / distance, the
  // target origin by c_O / distance in O, X_EC's t_z by 1.
  Eigen::VectorXd ScaleGauge(double distance) const {
    const int n = layout.num_free();
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n + 12);
    v.head(n) = -layout.ModelVectorFromPoints(target.points_O) / distance;
    v.segment<3>(n + 3) = X_BO.inverse() * centre_B / distance;
    v[n + 11] = 1.0;
    return v;
  }
  // Whether the information leaves v unseen: |H v| against |H| |v|.
  static double Seen(const HandEyeBound& bound, const Eigen::VectorXd& v) {
    return (bound.information * v).norm() / (bound.information.norm() * v.norm());
  }
};

HandEyeExcitationOptions Cone(double half_angle_deg, double roll_deg) {
  HandEyeExcitationOptions cone;
  cone.cone_half_angle = half_angle_deg * kDeg;
  cone.roll_amplitude = roll_deg * kDeg;
  return cone;
}

TEST(HandEyeExcitationTest, ConeCamerasAimAtTheCentreFromTheDistance) {
  const Shipped s;
  const HandEyeExcitationOptions cone = Cone(18.0, 20.0);
  const std::vector<Pose> X_BC = ExcitationCameraPoses(cone, s.centre_B, s.axis_B, 90);
  ASSERT_EQ(X_BC.size(), 90u);
  for (const Pose& X : X_BC) {
    EXPECT_NEAR((X.translation() - s.centre_B).norm(), 0.25, 1e-12);
    const Vector3 centre_C = X.inverse() * s.centre_B;
    EXPECT_LT(centre_C.head<2>().norm(), 1e-12);  // on the optical axis
    const double off_axis = std::acos((X.translation() - s.centre_B).normalized().dot(s.axis_B));
    EXPECT_NEAR(off_axis, 18.0 * kDeg, 1e-9);
  }
  // The flange follows the camera.
  const std::vector<Pose> X_BE = FlangePoses(X_BC, s.camera.X_EC);
  EXPECT_TRUE((X_BE[7] * s.camera.X_EC).isApprox(X_BC[7], 1e-12));
}

TEST(HandEyeExcitationTest, OptionsNameTheField) {
  HandEyeExcitationOptions options;
  options.cone_half_angle = M_PI / 2.0;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "hand-eye excitation options: cone_half_angle: expected an angle in "
                       "(0, pi/2) rad"));
  options = {};
  options.depth_amplitude = 0.25;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "depth_amplitude: expected a depth in [0, distance) m, received 0.25"));
  HandEyeObservabilityOptions study;
  study.frames = {78, 0};
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { study.Validate(); }),
                       "hand-eye observability options: frames[1]: expected a count >= 1, received 0"));
}

// (a) The cone about the line of sight at constant distance: X_EC's translation along the
// optical axis trades with the model's scale, exactly, whatever the duration, cone or roll.
TEST(HandEyeObservabilityTest, ConeLeavesTheAxialTranslationTradedWithScale) {
  const Shipped s;
  for (const int frames : {30, 78, 300, 900}) {
    for (const double half_angle : {15.0, 20.0}) {
      for (const double roll : {0.0, 20.0, 60.0}) {
        const HandEyeBound bound = s.Bound(Cone(half_angle, roll), frames);
        SCOPED_TRACE(::testing::Message() << frames << " frames, cone " << half_angle
                                          << " deg, roll " << roll << " deg");
        EXPECT_EQ(bound.analysis.num_unknowns, 21);
        EXPECT_EQ(bound.analysis.rank, 20);
        ASSERT_EQ(bound.analysis.null_directions.size(), 1u);
        const NullDirection& d = bound.analysis.null_directions[0];
        EXPECT_EQ(HandEyeUnknownNames(s.layout)[d.pivot], "X_EC.t_z[C]") << d.description;
        // The null direction is the scale gauge, and the gauge is unseen.
        EXPECT_LT((d.direction - s.ScaleGauge(0.25)).norm(), 1e-6 * s.ScaleGauge(0.25).norm())
            << d.description;
        EXPECT_LT(Shipped::Seen(bound, s.ScaleGauge(0.25)), 1e-12);
        // Everything else is observed: the next eigenvalue is far above the threshold.
        EXPECT_GT(bound.analysis.relative_eigenvalues[1], 1e-8);
      }
    }
  }
}

// (b) A single-axis swing (about e_v = y_B through the aim point, no roll) leaves the
// translation along the swing axis unobservable too, and the rotation about that axis.
TEST(HandEyeObservabilityTest, SwingAlsoLeavesTheAxisOpen) {
  const Shipped s;
  HandEyeExcitationOptions swing = Cone(18.0, 0.0);
  swing.single_axis = true;
  for (const int frames : {78, 300}) {
    const HandEyeBound bound = s.Bound(swing, frames);
    std::cout << "swing, " << frames << " frames: rank " << bound.analysis.rank << "\n";
    for (const NullDirection& d : bound.analysis.null_directions) {
      std::cout << "  " << d.description << "\n";
    }
    EXPECT_EQ(bound.analysis.rank, 18);
    EXPECT_LT(Shipped::Seen(bound, s.ScaleGauge(0.25)), 1e-12);
    // Translation along the axis: every camera, and the target with them, moved along e_v.
    const int n = s.layout.num_free();
    const Vector3 e_v = s.axis_B.cross(Vector3::UnitX());
    const Pose X_BC0 = ExcitationCameraPoses(swing, s.centre_B, s.axis_B, 1)[0];
    Eigen::VectorXd along = Eigen::VectorXd::Zero(n + 12);
    along.segment<3>(n + 3) = s.X_BO.linear().transpose() * e_v;
    along.segment<3>(n + 9) = X_BC0.linear().transpose() * e_v;
    EXPECT_LT(Shipped::Seen(bound, along), 1e-12);
    // Rotation about the axis through the aim point: every camera and the target turned
    // about it alike. In C the axis line is c_C + lambda e_v_C; rotating about it by omega
    // moves the origin by omega e_v_C x (0 - c_C).
    const Vector3 e_v_C = X_BC0.linear().transpose() * e_v;
    const Vector3 c_C = X_BC0.inverse() * s.centre_B;
    const Vector3 c_O = s.X_BO.inverse() * s.centre_B;
    const Vector3 e_v_O = s.X_BO.linear().transpose() * e_v;
    Eigen::VectorXd about = Eigen::VectorXd::Zero(n + 12);
    about.segment<3>(n) = e_v_O;
    about.segment<3>(n + 3) = -e_v_O.cross(c_O);
    about.segment<3>(n + 6) = e_v_C;
    about.segment<3>(n + 9) = -e_v_C.cross(c_C);
    EXPECT_LT(Shipped::Seen(bound, about), 1e-12);
  }
  // With the roll added (no longer a single axis), only the scale gauge is left.
  swing.roll_amplitude = 20.0 * kDeg;
  EXPECT_EQ(s.Bound(swing, 300).analysis.rank, 20);
}

// (c) A depth change, an aim-point wobble and a roll make everything observable.
TEST(HandEyeObservabilityTest, RichExcitationObservesEverything) {
  const Shipped s;
  HandEyeBoundOptions options;
  options.pixel_std = s.camera.pixel_noise_std;
  ASSERT_EQ(options.pixel_std, 0.5);
  // The claim (the largest axis): 0.18 mm / 0.046 deg at 78 frames, 0.08 mm /
  // 0.017 deg at 300; asserted within a factor of 2 either way.
  const struct {
    int frames;
    double claimed_mm, claimed_deg;
  } claims[] = {{78, 0.18, 0.046}, {300, 0.08, 0.017}};
  auto report = [&](const char* what, const HandEyeExcitationOptions& excitation, int frames,
                    double claimed_mm, double claimed_deg, double* t_mm, double* r_deg) {
    const HandEyeBound bound = s.Bound(excitation, frames, options);
    ASSERT_TRUE(bound.analysis.full_rank()) << bound.analysis.relative_eigenvalues.transpose();
    *t_mm = 1e3 * bound.X_EC_translation_std.maxCoeff();
    *r_deg = bound.X_EC_rotation_std.maxCoeff() / kDeg;
    std::cout << what << ", " << frames << " frames (" << frames / 30.0
              << " s): X_EC translation std [" << 1e3 * bound.X_EC_translation_std.transpose()
              << "] mm (max " << *t_mm << ", claimed " << claimed_mm << "), rotation std ["
              << bound.X_EC_rotation_std.transpose() / kDeg << "] deg (max " << *r_deg
              << ", claimed " << claimed_deg << "), model std max "
              << 1e3 * bound.model_std.maxCoeff() << " mm, smallest relative eigenvalue "
              << bound.analysis.relative_eigenvalues[0] << "\n";
  };
  for (const auto& claim : claims) {
    double t_mm = 0.0, r_deg = 0.0;
    report("rich excitation", RichHandEyeExcitation(), claim.frames, claim.claimed_mm,
           claim.claimed_deg, &t_mm, &r_deg);
    ::testing::Test::RecordProperty("t_mm_" + std::to_string(claim.frames), std::to_string(t_mm));
    ::testing::Test::RecordProperty("r_deg_" + std::to_string(claim.frames),
                                    std::to_string(r_deg));
    EXPECT_GT(t_mm, claim.claimed_mm / 2.0);
    EXPECT_LT(t_mm, claim.claimed_mm * 2.0);
    EXPECT_GT(r_deg, claim.claimed_deg / 2.0);
    EXPECT_LT(r_deg, claim.claimed_deg * 2.0);
  }
  // The same ingredients at slower periods (depth 3 s, wobble 5 s, roll 3.3 s): at 10 s as
  // good, but at 2.6 s no cycle is complete and the axial translation is several times worse
  // (docs/decoupled_ekf.md): what decides the early bound is how much of each has been seen.
  HandEyeExcitationOptions slow = RichHandEyeExcitation();
  slow.depth_period = 3.0;
  slow.aim_period = 5.0;
  slow.roll_period = 3.3;
  double slow_t_78 = 0.0, slow_r_78 = 0.0, slow_t_300 = 0.0, slow_r_300 = 0.0;
  report("slow rich excitation", slow, 78, 0.18, 0.046, &slow_t_78, &slow_r_78);
  report("slow rich excitation", slow, 300, 0.08, 0.017, &slow_t_300, &slow_r_300);
  EXPECT_GT(slow_t_78, 0.18 * 3.0);
  EXPECT_LT(slow_t_300, 0.08 * 2.0);
  EXPECT_LT(slow_r_300, 0.017 * 2.0);
  // Each ingredient alone breaks the scale gauge: the cone with a depth change, or with the
  // aim point wobbling, is full rank.
  HandEyeExcitationOptions depth = Cone(18.0, 20.0);
  depth.depth_amplitude = 0.04;
  EXPECT_EQ(s.Bound(depth, 300).analysis.rank, 21);
  HandEyeExcitationOptions wobble = Cone(18.0, 20.0);
  wobble.aim_amplitude = 0.02;
  EXPECT_EQ(s.Bound(wobble, 300).analysis.rank, 21);
}

// The paper's excitation (section V.B) translates the camera on an ellipse without turning
// it: every camera then moves by the same R_BE t for an X_EC translation t, which the target's
// pose absorbs, so X_EC's translation is wholly unobservable (its rotation is seen, against
// the known path).
TEST(HandEyeObservabilityTest, TranslationOnlyLeavesTheWholeTranslationOpen) {
  const Shipped s;
  std::vector<Pose> X_BE;
  for (int k = 0; k < 300; ++k) {
    const double t = k / 30.0;
    const Vector3 p_BC = s.centre_B + Vector3(0.05 * std::cos(2.0 * M_PI * t / 4.0),
                                              0.03 * std::sin(2.0 * M_PI * t / 4.0), 0.25);
    // Looking straight down.
    X_BE.push_back(MakePose(Matrix3(Eigen::AngleAxisd(M_PI, Vector3::UnitX())), p_BC) *
                   s.camera.X_EC.inverse());
  }
  const HandEyeBound bound = HandEyeCramerRaoBound(s.pinhole, s.layout, s.target.points_O, s.X_BO,
                                                   s.camera.X_EC, X_BE);
  EXPECT_EQ(bound.analysis.rank, 18);
  for (const NullDirection& d : bound.analysis.null_directions) {
    EXPECT_TRUE(Contains(HandEyeUnknownNames(s.layout)[d.pivot], "X_EC.t_")) << d.description;
  }
}

// (d) One known length of the target fixes the scale, and with it X_EC's axial translation.
TEST(HandEyeObservabilityTest, AKnownLengthRemovesTheScaleGauge) {
  const Shipped s;
  HandEyeBoundOptions options;
  options.known_distances.push_back(
      {s.layout.origin_index(), s.layout.axis_index(), 1e-4});  // |5-1| to 0.1 mm
  for (const int frames : {78, 300}) {
    const HandEyeBound bound = s.Bound(Cone(18.0, 20.0), frames, options);
    EXPECT_EQ(bound.analysis.rank, 21) << frames << " frames";
    EXPECT_TRUE(std::isfinite(bound.X_EC_translation_std.z()));
  }
  // So does a prior on X_EC's axial translation alone (the online gauge hold).
  HandEyeBoundOptions prior;
  prior.hand_eye_prior = HandEyePrior{s.camera.X_EC, Vector3::Constant(INFINITY),
                                      Vector3(INFINITY, INFINITY, 0.001)};
  const HandEyeBound held = s.Bound(Cone(18.0, 20.0), 300, prior);
  EXPECT_EQ(held.analysis.rank, 21);
  // Along the gauge only the prior informs: its std exactly.
  EXPECT_NEAR(held.X_EC_translation_std.z(), 0.001, 1e-9);
}

TEST(HandEyeObservabilityTest, StudyTableHasEveryCase) {
  const Shipped s;
  HandEyeObservabilityOptions options;
  options.frames = {78, 300};
  const std::vector<HandEyeObservabilityRow> rows =
      RunHandEyeObservabilityStudy(s.pinhole, s.layout, s.target.points_O, s.camera.X_EC, options);
  ASSERT_EQ(rows.size(), 8u);
  const int expected_rank[] = {20, 18, 21, 21};
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].bound.analysis.rank, expected_rank[i % 4]) << rows[i].label;
  }
  EXPECT_EQ(rows[2].label, "(c) rich");
  EXPECT_NEAR(rows[6].duration_s, 10.0, 1e-12);
  const std::string table = FormatHandEyeObservability(rows);
  std::cout << table;
  EXPECT_TRUE(Contains(table, "| (c) rich | 300 | 10.00 | 21 of 21 |"));
  EXPECT_TRUE(Contains(table, "(a) cone, 78 frames: X_EC.t_z[C] +1"));
}

}  // namespace
}  // namespace pbvs
