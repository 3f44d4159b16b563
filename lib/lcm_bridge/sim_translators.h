#pragma once
// SIM_ROBOT_TRUTH (sim_robot_truth_t) <-> SimRobotTruth and SIM_TRUTH (sim_truth_t) <->
// SimTruth. Only the sim and the evaluation tools may use these (docs/DESIGN.md: the estimator
// and the controller never read SIM_*). Throws std::invalid_argument("...: expected X,
// received Y") on malformed input.

#include "lcm_bridge/bus_types.h"
#include "pbvs/sim_robot_truth_t.hpp"
#include "pbvs/sim_truth_t.hpp"

namespace pbvs {

// Checks: num_joints >= 0 and == position.size(); position finite; utime >= 0.
SimRobotTruth FromLcm(const sim_robot_truth_t& message);
sim_robot_truth_t ToLcm(const SimRobotTruth& truth);

// Checks: every pose field finite; num_features >= 0 and equal to every array's size; labels
// unique; points_O, u, v finite; utime, image_seq >= 0.
SimTruth FromLcm(const sim_truth_t& message);
sim_truth_t ToLcm(const SimTruth& truth);

}  // namespace pbvs
