#pragma once
// How hard the arm actually moved in a recorded run, from the simulator's true joint angles
// (SIM_ROBOT_TRUTH): peak joint speed and acceleration, to check a motion against the robot
// sim's limits (robot.yaml max_velocity, robot_sim.yaml max_acceleration).

#include <Eigen/Core>
#include <vector>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct JointMotionPeaks {
  int samples = 0;                   // truth samples used
  Eigen::VectorXd max_speed;         // rad/s per joint
  Eigen::VectorXd max_acceleration;  // rad/s^2 per joint
};

// Differences over spans of at least `span_s` (speed: positions that far apart; acceleration:
// speeds whose midpoints are that far apart). The truth is stamped with the sim's wall clock,
// whose jitter would swamp differences of neighbouring 10 ms samples. Samples with a joint
// count other than the first's, or not later than the previous one, are skipped.
JointMotionPeaks EvaluateJointMotion(const std::vector<SimRobotTruth>& truth, double span_s = 0.1);

}  // namespace pbvs
