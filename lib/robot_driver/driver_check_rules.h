#pragma once
// The rules of pbvs_driver_check, judged from the trace of its script
// (robot_driver/driver_check_plan.h): each with pass/fail and the figure behind the verdict,
// so a driver author sees what to fix. Pure functions of the trace and the options.

#include <string>
#include <vector>

#include "robot_driver/driver_check_plan.h"

namespace pbvs {

struct RuleResult {
  std::string rule;    // what the contract demands, in a few words
  bool pass = false;
  std::string figure;  // what was measured
};

std::vector<RuleResult> JudgeDriver(const DriverTrace& trace, const DriverCheckOptions& options);

// The table printed by the tool: one line per rule, "PASS"/"FAIL", then the summary line.
std::string FormatRules(const std::vector<RuleResult>& results);

// The stamp error of samples in motion, s: for each sample with a neighbour on either side,
// the residual of a quadratic through it and its neighbours within +-2 samples (time =
// stamps), divided by the local speed. A stamp that is not the read time shows as a residual
// (the position belongs to another time); a constant offset cannot be seen this way.
// Samples slower than min_speed (rad/s) are left out. Exposed for its unit test.
std::vector<double> StampErrorsInMotion(const std::vector<double>& t_s,
                                        const std::vector<double>& q_rad, double min_speed);

}  // namespace pbvs
