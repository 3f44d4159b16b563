// The PBVS controller's step while servoing (lib/control/pbvs_controller.h): the
// ROBOT_STATUS and the TARGET_POSE of one camera frame in, the joint command out, as
// pbvs_controller does per pose (PBVS law with the arm Jacobian, velocity limits, clamping,
// the status report). Inputs are the paper_dekf trial's true poses and joints, which stay
// far from the goal, so the controller keeps servoing rather than converging.

#include <benchmark/benchmark.h>

#include <stdexcept>

#include "bench/bench_fixtures.h"
#include "control/controller_config.h"
#include "runtime/process.h"

namespace pbvs::bench {
namespace {

constexpr int64_t kStatusAgeUs = 5000;  // the status the pose arrives with, 5 ms old
constexpr int64_t kPoseAgeUs = 20000;   // exposure to pose, as on the bus

RobotStatus StatusAt(const JointVector& q, int64_t utime) {
  RobotStatus status;
  status.joints.utime = utime;
  status.joints.position = q;
  status.joints.velocity = JointVector::Zero(q.size());
  status.commanded_position = q;
  status.mode = RobotMode::kTracking;
  return status;
}

PoseEstimate PoseAt(const Pose& X_EO, int64_t utime) {
  PoseEstimate pose;
  pose.utime = utime;
  pose.publish_utime = utime + kPoseAgeUs;
  pose.status = PoseEstimateStatus::kTracking;
  pose.X_EO = X_EO;
  pose.num_features_used = 5;
  return pose;
}

void BM_ControllerStep(benchmark::State& state) {
  const PaperDekfRun& f = PaperDekf();
  const ControllerConfig config = LoadControllerConfig(DefaultConfigPath("controller.yaml"));
  PbvsController controller(config.robot.arm, config.camera.X_EC, config.robot.home_position,
                            config.controller);
  ModelEstimate model;
  model.converged = true;  // straight to SERVO: no excitation
  controller.OnModel(model);
  const int64_t period_us = static_cast<int64_t>(1e6 / f.scenario.camera_rate);
  int64_t exposure = period_us;
  size_t i = 0;
  auto step = [&] {
    const SimulatedFrame& frame = f.frames[i];
    const int64_t now = exposure + kPoseAgeUs;
    controller.OnRobotStatus(StatusAt(frame.q_true, now - kStatusAgeUs));
    ControllerOutput out = controller.OnPose(PoseAt(frame.X_EO_true, exposure), now);
    exposure += period_us;
    if (++i == f.frames.size()) i = 0;
    return out;
  };
  step();  // WAIT -> SERVO, after the reach check
  if (controller.mode() != ServoMode::kServo) {
    state.SkipWithError("the controller did not start servoing");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(step());
  if (controller.mode() != ServoMode::kServo) {
    state.SkipWithError("the controller left SERVO during the benchmark");
  }
}
BENCHMARK(BM_ControllerStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pbvs::bench
