#include "sim/camera/camera_sim.h"

#include <stdexcept>

namespace pbvs {

SimTruth ComputeViewTruth(const PinholeCamera& camera, const Pose& X_BE, const Pose& X_EC,
                          const Pose& X_BO, const TargetConfig& target) {
  SimTruth truth;
  truth.X_EO = X_BE.inverse() * X_BO;
  truth.X_BC = X_BE * X_EC;
  truth.labels = target.labels;
  truth.points_O = target.points_O;
  const int p = static_cast<int>(target.points_O.cols());
  truth.uv = Eigen::Matrix2Xd::Zero(2, p);
  truth.visible.assign(p, false);
  const Pose X_CO = truth.X_BC.inverse() * X_BO;
  for (int j = 0; j < p; ++j) {
    const Vector3 p_C = X_CO * Vector3(target.points_O.col(j));
    if (p_C.z() < PinholeCamera::kMinDepth) continue;
    truth.uv.col(j) = camera.Project(p_C);
    truth.visible[j] = camera.IsInImage(truth.uv.col(j));
  }
  return truth;
}

CameraSim::CameraSim(const CameraSimConfig& config)
    : config_(config),
      arm_(config.robot.arm),
      camera_(config.camera.intrinsics),
      renderer_(config.camera.intrinsics, config.renderer),
      sensor_(config.sensor) {
  renderer_.SetScene(BuildTargetScene(config_.scene));
}

CameraFrame CameraSim::Capture(const JointVector& q, int64_t exposure_utime, int64_t seq) {
  if (exposure_utime < 0 || seq < 0) {
    throw std::invalid_argument("CameraSim::Capture: expected utime, seq >= 0, received " +
                                std::to_string(exposure_utime) + ", " + std::to_string(seq));
  }
  const Pose X_BE = arm_.ForwardKinematics(q);
  CameraFrame frame;
  frame.truth = ComputeViewTruth(camera_, X_BE, config_.camera.X_EC, config_.scene.X_BO,
                                 config_.scene.target);
  frame.truth.utime = exposure_utime;
  frame.truth.image_seq = seq;
  frame.image = sensor_.Apply(renderer_.Render(frame.truth.X_BC));
  frame.image.utime = exposure_utime;
  frame.image.seq = seq;
  return frame;
}

}  // namespace pbvs
