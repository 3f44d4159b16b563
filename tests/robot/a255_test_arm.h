#pragma once
// The arm of config/robot.yaml, built by hand so the robot tests do not depend on the YAML
// loader. Keep the two in step.

#include <cmath>
#include <initializer_list>
#include <random>

#include "robot/serial_arm.h"

namespace pbvs {
namespace test {

inline DhJoint MakeJoint(const char* name, double a, double alpha, double d, double theta_offset,
                         double limit, double max_velocity) {
  DhJoint joint;
  joint.name = name;
  joint.a = a;
  joint.alpha = alpha;
  joint.d = d;
  joint.theta_offset = theta_offset;
  joint.min_position = -limit;
  joint.max_position = limit;
  joint.max_velocity = max_velocity;
  return joint;
}

inline double Degrees(double degrees) { return degrees * M_PI / 180.0; }

// Link dimensions, m.
constexpr double kShoulderHeight = 0.254;
constexpr double kUpperArm = 0.254;
constexpr double kForearm = 0.254;
constexpr double kWristToFlange = 0.05;

inline SerialArmOptions MakeA255ArmOptions() {
  SerialArmOptions options;
  options.joints = {
      MakeJoint("waist", 0.0, M_PI / 2, kShoulderHeight, 0.0, Degrees(175), 2.0),
      MakeJoint("shoulder", kUpperArm, 0.0, 0.0, M_PI / 2, Degrees(110), 2.0),
      MakeJoint("elbow", kForearm, 0.0, 0.0, -M_PI / 2, Degrees(130), 2.0),
      MakeJoint("wrist_pitch", 0.0, M_PI / 2, 0.0, 0.0, Degrees(110), 2.5),
      MakeJoint("wrist_roll", 0.0, 0.0, kWristToFlange, 0.0, Degrees(180), 3.0),
  };
  return options;
}

// config/robot.yaml's home_position.
inline JointVector A255HomePosition() {
  JointVector q(5);
  q << 0.0, Degrees(-35), Degrees(10), Degrees(25), 0.0;
  return q;
}

inline JointVector JointVectorOf(std::initializer_list<double> values) {
  JointVector q(static_cast<int>(values.size()));
  int i = 0;
  for (double value : values) q[i++] = value;
  return q;
}

// Uniform in [min + margin, max - margin] per joint.
inline JointVector RandomJointVector(const SerialArm& arm, double margin, std::mt19937* random) {
  JointVector q(arm.num_joints());
  for (int i = 0; i < arm.num_joints(); ++i) {
    const DhJoint& joint = arm.options().joints[i];
    std::uniform_real_distribution<double> uniform(joint.min_position + margin,
                                                   joint.max_position - margin);
    q[i] = uniform(*random);
  }
  return q;
}

}  // namespace test
}  // namespace pbvs
