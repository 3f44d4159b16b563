#include "robot/serial_arm.h"

#include "geometry/so3.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pbvs {
namespace {

// "joint 'elbow'" or, for a joint without a usable name, "joint 2".
std::string JointLabel(const DhJoint& joint, int index) {
  std::ostringstream label;
  if (joint.name.empty()) {
    label << "joint " << index;
  } else {
    label << "joint '" << joint.name << "'";
  }
  return label.str();
}

[[noreturn]] void ThrowJointError(const DhJoint& joint, int index, const char* field,
                                  const std::string& expected, double received) {
  std::ostringstream msg;
  msg << JointLabel(joint, index) << ": " << field << ": expected " << expected
      << ", received " << received;
  throw std::invalid_argument(msg.str());
}

void CheckFinite(const DhJoint& joint, int index, const char* field, double value,
                 const char* unit) {
  if (!std::isfinite(value)) {
    ThrowJointError(joint, index, field, std::string("a finite number (") + unit + ")", value);
  }
}

void CheckPose(const Pose& X, const char* name) { CheckRigid(X, name); }

void CheckMargin(double margin) {
  if (!std::isfinite(margin)) {
    std::ostringstream msg;
    msg << "joint limit margin: expected a finite number (rad), received " << margin;
    throw std::invalid_argument(msg.str());
  }
}

// X_{i-1,i} = Rz(theta) Tz(d) Tx(a) Rx(alpha), written out so FK costs no matrix products.
Pose DhTransform(const DhJoint& joint, double q) {
  const double theta = joint.theta_offset + q;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(joint.alpha), sa = std::sin(joint.alpha);
  Pose X = Pose::Identity();
  X.linear() << ct, -st * ca, st * sa,
                st, ct * ca, -ct * sa,
                0.0, sa, ca;
  X.translation() << joint.a * ct, joint.a * st, joint.d;
  return X;
}

}  // namespace

void SerialArmOptions::Validate() const {
  if (joints.empty()) {
    throw std::invalid_argument("joints: expected at least 1 joint, received 0");
  }
  std::set<std::string> names;
  for (int i = 0; i < static_cast<int>(joints.size()); ++i) {
    const DhJoint& joint = joints[i];
    if (joint.name.empty()) {
      throw std::invalid_argument(JointLabel(joint, i) +
                                  ": name: expected a non-empty string, received ''");
    }
    if (!names.insert(joint.name).second) {
      throw std::invalid_argument(JointLabel(joint, i) + ": name: expected a unique name, " +
                                  "received '" + joint.name + "' a second time");
    }
    CheckFinite(joint, i, "a", joint.a, "m");
    CheckFinite(joint, i, "alpha", joint.alpha, "rad");
    CheckFinite(joint, i, "d", joint.d, "m");
    CheckFinite(joint, i, "theta_offset", joint.theta_offset, "rad");
    CheckFinite(joint, i, "min_position", joint.min_position, "rad");
    CheckFinite(joint, i, "max_position", joint.max_position, "rad");
    if (!(joint.max_position > joint.min_position)) {
      std::ostringstream expected;
      expected << "a number > min_position (" << joint.min_position << " rad)";
      ThrowJointError(joint, i, "max_position", expected.str(), joint.max_position);
    }
    if (!std::isfinite(joint.max_velocity) || joint.max_velocity <= 0.0) {
      ThrowJointError(joint, i, "max_velocity", "a finite number > 0 (rad/s)",
                      joint.max_velocity);
    }
  }
  CheckPose(X_B0, "X_B0");
  CheckPose(X_NE, "X_NE");
}

SerialArm::SerialArm(const SerialArmOptions& options) : options_(options) {
  options_.Validate();
}

void SerialArm::CheckJointVector(const JointVector& q) const {
  if (q.size() != num_joints()) {
    std::ostringstream msg;
    msg << "joint vector q: expected " << num_joints() << " joint positions, received "
        << q.size();
    throw std::invalid_argument(msg.str());
  }
  for (int i = 0; i < num_joints(); ++i) {
    if (!std::isfinite(q[i])) {
      std::ostringstream msg;
      msg << "joint vector q[" << i << "] (" << options_.joints[i].name
          << "): expected a finite position (rad), received " << q[i];
      throw std::invalid_argument(msg.str());
    }
  }
}

Pose SerialArm::ForwardKinematics(const JointVector& q) const {
  CheckJointVector(q);
  Pose X_BE = options_.X_B0;
  for (int i = 0; i < num_joints(); ++i) X_BE = X_BE * DhTransform(options_.joints[i], q[i]);
  return X_BE * options_.X_NE;
}

ArmJacobian SerialArm::Jacobian(const JointVector& q) const {
  CheckJointVector(q);
  const int n = num_joints();
  // Joint i (0-based) turns about z of DH frame i (frame i-1 in the 1-based DH convention),
  // so collect those axes and origins in B on the way out to the flange.
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes_B(3, n), origins_B(3, n);
  Pose X_Bi = options_.X_B0;
  for (int i = 0; i < n; ++i) {
    axes_B.col(i) = X_Bi.linear().col(2);
    origins_B.col(i) = X_Bi.translation();
    X_Bi = X_Bi * DhTransform(options_.joints[i], q[i]);
  }
  const Vector3 p_BE = (X_Bi * options_.X_NE).translation();
  ArmJacobian J(6, n);
  for (int i = 0; i < n; ++i) {
    const Vector3 z_B = axes_B.col(i);
    J.block<3, 1>(0, i) = z_B.cross(p_BE - origins_B.col(i));
    J.block<3, 1>(3, i) = z_B;
  }
  return J;
}

bool SerialArm::WithinLimits(const JointVector& q, double margin) const {
  CheckJointVector(q);
  CheckMargin(margin);
  for (int i = 0; i < num_joints(); ++i) {
    const DhJoint& joint = options_.joints[i];
    if (q[i] < joint.min_position + margin || q[i] > joint.max_position - margin) return false;
  }
  return true;
}

JointVector SerialArm::ClampToLimits(const JointVector& q, double margin) const {
  CheckJointVector(q);
  CheckMargin(margin);
  JointVector clamped = q;
  for (int i = 0; i < num_joints(); ++i) {
    const DhJoint& joint = options_.joints[i];
    const double lower = joint.min_position + margin;
    const double upper = joint.max_position - margin;
    clamped[i] = lower <= upper ? std::clamp(q[i], lower, upper)
                                : 0.5 * (joint.min_position + joint.max_position);
  }
  return clamped;
}

Pose CameraPoseInBase(const SerialArm& arm, const JointVector& q, const Pose& X_EC) {
  return arm.ForwardKinematics(q) * X_EC;
}

}  // namespace pbvs
