#pragma once
// Monte Carlo runs of a closed-loop scenario in process (closed_loop_scenario.h) and their
// report: how many placements reach CONVERGED, how fast, how close to the goal, and for every
// run that does not, what PBVS_STATUS said it waited for.

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "sim/closed_loop/closed_loop_scenario.h"
#include "metrics/error_metrics.h"

namespace pbvs {

struct ClosedLoopSummary {
  int trials = 0;
  int reachable = 0;             // goal reachable for the true target
  int reachable_converged = 0;   // of those, reached CONVERGED
  int unreachable = 0;
  int unreachable_refused = 0;   // of those, ended refusing with REASON_GOAL_UNREACHABLE
  int unreachable_converged = 0; // of those, converged anyway (the check's tolerance)
  int silent = 0;                // not converged and PBVS_STATUS gave REASON_NONE
  int released = 0;              // reachable runs whose true goal releases a rotation
  SampleStatistics released_rotation_deg;  // of those, the rotation released
  int hand_eye_refined = 0;                // runs whose estimator applied a refined X_EC
  SampleStatistics told_X_EC_mm;           // every run: the X_EC error the configs were told
  SampleStatistics final_X_EC_mm;          // every run: the X_EC in use at the end, its error
  SampleStatistics final_X_EC_deg;
  SampleStatistics time_hand_eye_refined;  // s, refined runs
  SampleStatistics time_to_converged;      // s, converged reachable runs
  SampleStatistics time_to_servo;          // s
  SampleStatistics final_translation_mm;   // converged runs, true error at the end
  SampleStatistics final_rotation_deg;
  SampleStatistics holds;                  // per run
  SampleStatistics model_rmse_at_servo_mm;
  SampleStatistics final_model_rmse_mm;
  SampleStatistics features_lost_percent;
  SampleStatistics wall_seconds;           // per run
};
ClosedLoopSummary Summarise(const std::vector<ClosedLoopTrial>& trials);

struct ClosedLoopResults {
  std::string scenario;
  std::string file;
  std::string description;
  double pixel_noise_std = 0.0;  // px
  double duration = 0.0;         // s per run
  std::vector<ClosedLoopTrial> trials;
  ClosedLoopSummary summary;
  double wall_seconds = 0.0;
};

// Runs scenario.trials runs (TrialSetup), calling progress(done, total) after each.
ClosedLoopResults RunClosedLoopExperiment(
    const ClosedLoopScenario& scenario,
    const std::function<void(int, int, const ClosedLoopTrial&)>& progress = {});

// The summary table, then one row per run that did not converge or was refused.
void WriteClosedLoopMarkdown(const ClosedLoopResults& results, std::ostream& out);
// Everything, per run included.
void WriteClosedLoopJson(const ClosedLoopResults& results, std::ostream& out);

}  // namespace pbvs
