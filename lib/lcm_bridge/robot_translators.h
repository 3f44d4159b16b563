#pragma once
// ROBOT_STATUS (robot_status_t) and ROBOT_COMMAND (robot_command_t) <-> RobotStatus and
// RobotCommand. FromLcm validates what arrives on the bus; ToLcm refuses to publish what
// FromLcm would reject. Both throw std::invalid_argument("...: expected X, received Y").

#include "lcm_bridge/bus_types.h"
#include "pbvs/robot_command_t.hpp"
#include "pbvs/robot_status_t.hpp"

namespace pbvs {

// Pass as expected_num_joints to accept any joint count (still checked for consistency).
inline constexpr int kAnyNumJoints = -1;

// Checks: num_joints >= 0 and equal to every array's size (and to expected_num_joints unless
// kAnyNumJoints), all values finite, mode a MODE_* constant, fault_flags only FAULT_* bits,
// counters and times >= 0.
RobotStatus FromLcm(const robot_status_t& message, int expected_num_joints = kAnyNumJoints);
robot_status_t ToLcm(const RobotStatus& status);

// Checks: num_joints as above, position and velocity finite, times >= 0.
RobotCommand FromLcm(const robot_command_t& message, int expected_num_joints = kAnyNumJoints);
robot_command_t ToLcm(const RobotCommand& command);

}  // namespace pbvs
