#pragma once
// A serial arm described by standard Denavit-Hartenberg parameters (the default config is a
// CRS A255 / SRS-M1A-like 5-DOF arm: waist, shoulder, elbow, wrist pitch, wrist roll).
// Frames: B the robot base (z up), E the end-effector flange, C the wrist camera.
// Inverse kinematics lives in robot/inverse_kinematics.h.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

// One joint's standard DH row: X_{i-1,i} = Rz(theta_offset + q) Tz(d) Tx(a) Rx(alpha).
struct DhJoint {
  std::string name;
  double a = 0.0;             // m
  double alpha = 0.0;         // rad
  double d = 0.0;             // m
  double theta_offset = 0.0;  // rad, added to the joint angle
  double min_position = -M_PI;  // rad
  double max_position = M_PI;   // rad
  double max_velocity = 1.0;    // rad/s
};

struct SerialArmOptions {
  std::vector<DhJoint> joints;
  Pose X_B0 = Pose::Identity();  // DH frame 0 in the base frame
  Pose X_NE = Pose::Identity();  // flange E in the last DH frame N
  // Throws std::invalid_argument naming the joint and field that is wrong.
  void Validate() const;
};

using JointVector = Eigen::VectorXd;
// Geometric Jacobian: rows [v_B; w_B] (linear velocity of the E origin and angular velocity
// of E, both expressed in B), columns the joints.
using ArmJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class SerialArm {
 public:
  explicit SerialArm(const SerialArmOptions& options);

  int num_joints() const { return static_cast<int>(options_.joints.size()); }
  const SerialArmOptions& options() const { return options_; }

  // Forward kinematics X_BE(q). Throws std::invalid_argument if q has the wrong size or is
  // not finite.
  Pose ForwardKinematics(const JointVector& q) const;
  // Geometric Jacobian at q (6 x n), see ArmJacobian.
  ArmJacobian Jacobian(const JointVector& q) const;

  // True if every joint is in [min + margin, max - margin] (margin in rad, finite).
  bool WithinLimits(const JointVector& q, double margin = 0.0) const;
  // Clamps q into [min + margin, max - margin] per joint. A margin wider than half a joint's
  // range puts that joint at the middle of its range.
  JointVector ClampToLimits(const JointVector& q, double margin = 0.0) const;

 private:
  void CheckJointVector(const JointVector& q) const;
  SerialArmOptions options_;
};

// Wrist camera pose X_BC = X_BE(q) * X_EC.
Pose CameraPoseInBase(const SerialArm& arm, const JointVector& q, const Pose& X_EC);

}  // namespace pbvs
