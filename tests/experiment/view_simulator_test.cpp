#include "experiment/view_simulator.h"

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"
#include "test_support/scenario_fixtures.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Contains;

TEST(ViewSimulatorTest, SolveViewPutsTheCameraAtTheView) {
  const Scenario scenario = test::NoiseFreeScenario("paper_table1", 1);
  const ViewSimulator simulator(scenario);
  for (const CameraView& view : scenario.views) {
    const JointVector q = simulator.SolveView(view, scenario.robot.home_position);
    const Pose X_BC = CameraPoseInBase(simulator.arm(), q, scenario.camera.X_EC);
    EXPECT_LT(test::TranslationError(X_BC, view.X_BC()), 1e-6);
    EXPECT_LT(test::RotationError(X_BC, view.X_BC()), 1e-6);
    EXPECT_TRUE(simulator.arm().WithinLimits(q));
  }
}

TEST(ViewSimulatorTest, TruePixelsAreTheHandProjection) {
  const Scenario scenario = test::NoiseFreeScenario("paper_table1", 1);
  const ViewSimulator simulator(scenario);
  const JointVector q = simulator.SolveView(scenario.views[1], scenario.robot.home_position);
  std::mt19937_64 rng(3);
  const SimulatedFrame frame = simulator.Simulate(123456, q, &rng);

  const Pose X_BE = simulator.arm().ForwardKinematics(q);
  const Pose X_CO = (X_BE * scenario.camera.X_EC).inverse() * scenario.X_BO;
  const CameraIntrinsics& k = scenario.camera.intrinsics;
  ASSERT_EQ(frame.uv_true.cols(), 5);
  for (int j = 0; j < 5; ++j) {
    const Vector3 p_C = X_CO * scenario.target.points_O.col(j);
    ASSERT_GT(p_C.z(), 0.2);
    const Vector2 uv(k.u0 + k.px * p_C.x() / p_C.z(), k.v0 + k.py * p_C.y() / p_C.z());
    EXPECT_LT((frame.uv_true.col(j) - uv).norm(), 1e-9) << "feature " << j;
  }
  // Noise-free: the estimator sees the truth, every feature inside the image.
  EXPECT_EQ(frame.view.utime, 123456);
  EXPECT_EQ(frame.view.uv_px, frame.uv_true);
  EXPECT_EQ(frame.view.found, std::vector<bool>(5, true));
  EXPECT_TRUE(frame.view.X_BE.isApprox(X_BE, 1e-15));
  EXPECT_TRUE(frame.X_BE_true.isApprox(X_BE, 1e-15));
  EXPECT_EQ(frame.q_true, q);
  EXPECT_TRUE(frame.X_EO_true.isApprox(X_BE.inverse() * scenario.X_BO, 1e-12));
}

TEST(ViewSimulatorTest, PixelNoiseHasTheScenarioStd) {
  Scenario scenario = test::NoiseFreeScenario("paper_table1", 1);
  scenario.pixel_noise_std = 0.5;
  const ViewSimulator simulator(scenario);
  const JointVector q = simulator.SolveView(scenario.views[0], scenario.robot.home_position);
  std::mt19937_64 rng(11);
  double sum = 0.0, squares = 0.0;
  int n = 0;
  for (int i = 0; i < 400; ++i) {
    const SimulatedFrame frame = simulator.Simulate(i, q, &rng);
    const Eigen::Matrix2Xd noise = frame.view.uv_px - frame.uv_true;
    sum += noise.sum();
    squares += noise.squaredNorm();
    n += static_cast<int>(noise.size());
  }
  EXPECT_NEAR(sum / n, 0.0, 0.03);
  EXPECT_NEAR(std::sqrt(squares / n), 0.5, 0.03);

  // The same generator state gives the same noise.
  std::mt19937_64 a(5), b(5), c(6);
  EXPECT_EQ(simulator.Simulate(0, q, &a).view.uv_px, simulator.Simulate(0, q, &b).view.uv_px);
  EXPECT_NE(simulator.Simulate(0, q, &a).view.uv_px, simulator.Simulate(0, q, &c).view.uv_px);
}

TEST(ViewSimulatorTest, EncodersAreQuantisedToTheResolution) {
  Scenario scenario = test::NoiseFreeScenario("paper_table1", 1);
  const double resolution = 0.01;
  scenario.encoder_resolution = resolution;
  const ViewSimulator simulator(scenario);
  const JointVector q = simulator.SolveView(scenario.views[0], scenario.robot.home_position);
  // Joint angles a little off the encoder grid, by less than half a step either way.
  JointVector q_grid = q, q_true = q;
  for (int i = 0; i < q.size(); ++i) {
    q_grid[i] = std::round(q[i] / resolution) * resolution;
    q_true[i] = q_grid[i] + (i % 2 == 0 ? 0.4 : -0.4) * resolution;
  }
  std::mt19937_64 rng(1);
  const SimulatedFrame frame = simulator.Simulate(0, q_true, &rng);
  EXPECT_TRUE(frame.view.X_BE.isApprox(simulator.arm().ForwardKinematics(q_grid), 1e-14));
  EXPECT_TRUE(frame.X_BE_true.isApprox(simulator.arm().ForwardKinematics(q_true), 1e-14));
  EXPECT_GT(test::TranslationError(frame.view.X_BE, frame.X_BE_true), 1e-4);
  // The pixels come from the true pose, not the measured one.
  const Pose X_CO = (frame.X_BE_true * scenario.camera.X_EC).inverse() * scenario.X_BO;
  EXPECT_LT((frame.uv_true.col(0) -
             simulator.camera().Project(X_CO * scenario.target.points_O.col(0)))
                .norm(),
            1e-9);
}

TEST(ViewSimulatorTest, FeaturesOutsideTheImageOrBehindTheCamera) {
  Scenario scenario = test::NoiseFreeScenario("paper_table1", 1);
  const Scenario reference = scenario;
  const ViewSimulator reference_simulator(reference);
  const JointVector q =
      reference_simulator.SolveView(scenario.views[0], scenario.robot.home_position);
  std::mt19937_64 rng(1);

  // 0.3 m to the side at 0.25 m depth: about 900 px off the image.
  scenario.X_BO.translation().y() += 0.3;
  {
    const ViewSimulator simulator(scenario);
    const SimulatedFrame frame = simulator.Simulate(0, q, &rng);
    EXPECT_EQ(frame.view.found, std::vector<bool>(5, false));
    EXPECT_TRUE(frame.uv_true.allFinite());
  }
  // Above the camera, which looks down.
  scenario.X_BO.translation() << 0.35, -0.07, 1.0;
  {
    const ViewSimulator simulator(scenario);
    const SimulatedFrame frame = simulator.Simulate(0, q, &rng);
    EXPECT_EQ(frame.view.found, std::vector<bool>(5, false));
    EXPECT_TRUE(frame.uv_true.array().isNaN().all());
  }
}

TEST(ViewSimulatorTest, UnreachableViewThrows) {
  const Scenario scenario = test::NoiseFreeScenario("paper_table1", 1);
  const ViewSimulator simulator(scenario);
  CameraView far;
  far.camera_position_B = Vector3(2.0, 0.0, 0.27);
  const std::string message = test::ErrorOf<std::runtime_error>(
      [&] { simulator.SolveView(far, scenario.robot.home_position); });
  EXPECT_TRUE(Contains(message, "expected"));
  EXPECT_TRUE(Contains(message, "received"));
  EXPECT_TRUE(Contains(message, scenario.file));
  EXPECT_TRUE(Contains(message, "0.27"));
}

TEST(ViewSimulatorTest, KeepsItsOwnCopyOfTheScenario) {
  // A simulator made from a scenario that then changes or goes away still simulates the
  // scenario it was made from.
  Scenario scenario = test::NoiseFreeScenario("paper_table1", 1);
  const auto simulator = std::make_unique<ViewSimulator>(scenario);
  const JointVector q = simulator->SolveView(scenario.views[0], scenario.robot.home_position);
  std::mt19937_64 rng(1);
  const SimulatedFrame before = simulator->Simulate(0, q, &rng);
  scenario.X_BO.translation().x() += 0.05;
  scenario.pixel_noise_std = 3.0;
  scenario.target.points_O.setZero();
  const SimulatedFrame after = simulator->Simulate(0, q, &rng);
  EXPECT_EQ(after.uv_true, before.uv_true);
  EXPECT_EQ(after.view.uv_px, before.view.uv_px);
  EXPECT_TRUE(simulator->true_points_O().isApprox(
      test::ShippedScenario("paper_table1").target.points_O));
}

TEST(ViewSimulatorTest, EllipsePlan) {
  Scenario scenario = test::NoiseFreeScenario("paper_dekf", 1);
  scenario.duration = 2.0;
  const ViewSimulator simulator(scenario);
  const std::vector<JointVector> plan = simulator.PlanEllipse();
  ASSERT_EQ(plan.size(), 61u);  // t = 0, 1/30, ..., 2 s
  const EllipseMotion& m = scenario.motion;
  for (size_t i = 0; i < plan.size(); i += 7) {
    const double phase = 2.0 * M_PI * (static_cast<double>(i) / scenario.camera_rate) / m.period;
    CameraView view;
    view.camera_position_B =
        m.center_B + Vector3(m.radii.x() * std::cos(phase), m.radii.y() * std::sin(phase), 0.0);
    view.yaw = m.yaw;
    const Pose X_BC = CameraPoseInBase(simulator.arm(), plan[i], scenario.camera.X_EC);
    EXPECT_LT(test::TranslationError(X_BC, view.X_BC()), 1e-6) << "frame " << i;
    EXPECT_LT(test::RotationError(X_BC, view.X_BC()), 1e-6) << "frame " << i;
  }
  // Consecutive frames are close: the IK follows the motion continuously.
  for (size_t i = 1; i < plan.size(); ++i) {
    EXPECT_LT((plan[i] - plan[i - 1]).cwiseAbs().maxCoeff(), 0.1) << "frame " << i;
  }
}

}  // namespace
}  // namespace pbvs
