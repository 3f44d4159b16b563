#include "robot/camera_motion.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "robot/inverse_kinematics.h"

namespace pbvs {

Pose CameraView::X_BC() const {
  const Matrix3 R_BC = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix() *
                       Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix();
  return MakePose(R_BC, camera_position_B);
}

CameraView EllipseMotion::ViewAt(double t) const {
  const double phase = 2.0 * M_PI * t / period;
  CameraView view;
  view.camera_position_B =
      center_B + Vector3(radii.x() * std::cos(phase), radii.y() * std::sin(phase), 0.0);
  view.yaw = yaw;
  return view;
}

void EllipseMotion::Validate() const {
  std::ostringstream msg;
  if (!center_B.allFinite() || !radii.allFinite() || !std::isfinite(yaw)) {
    msg << "ellipse motion: expected finite center, radii and yaw, received NaN or infinity";
  } else if (!(period > 0.0) || !std::isfinite(period)) {
    msg << "ellipse motion: period: expected a finite number > 0 s, received " << period;
  } else if (radii.minCoeff() < 0.0) {
    msg << "ellipse motion: radii: expected numbers >= 0 m, received [" << radii.transpose()
        << "]";
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

JointVector SolveCameraView(const SerialArm& arm, const Pose& X_EC, const CameraView& view,
                            const JointVector& seed) {
  const IkResult ik = SolveInverseKinematics(arm, view.X_BC() * X_EC.inverse(), seed);
  if (!ik.converged || ik.position_error > 1e-6 || ik.rotation_error > 1e-6) {
    std::ostringstream msg;
    msg << "the arm cannot put the camera at [" << view.camera_position_B.transpose()
        << "] m looking down with yaw " << view.yaw * 180.0 / M_PI
        << " deg: expected an exact inverse-kinematics solution, received errors "
        << ik.position_error << " m, " << ik.rotation_error << " rad";
    throw std::runtime_error(msg.str());
  }
  return ik.q;
}

}  // namespace pbvs
