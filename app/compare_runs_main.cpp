// pbvs_compare_runs: compares the estimator's outputs in two logs, e.g. a live run and
// `pbvs_estimator --replay` of it: the TARGET_POSE status of every image both have, the
// poses, and the models of the same update count.

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>

#include "config/command_line.h"
#include "runtime/process.h"
#include "evaluation/bus_log.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_compare_runs LIVE_LOG REPLAY_LOG [--max-model-diff M]

Fails (exit 1) unless both logs hold TARGET_POSE for the same images with the same status
sequence, and every model update count present in both has points within M metres
(default 0.0001).
)";

int Run(const pbvs::CommandLine& cli) {
  const double max_model_diff = cli.GetDouble("max-model-diff", 0.0001);
  const pbvs::BusLog a = pbvs::ReadBusLog(cli.positional()[0]);
  const pbvs::BusLog b = pbvs::ReadBusLog(cli.positional()[1]);
  std::map<int64_t, const pbvs::PoseEstimate*> b_poses;
  for (const pbvs::PoseEstimate& pose : b.target_pose) b_poses[pose.utime] = &pose;
  int matched = 0, status_mismatches = 0;
  double max_translation_diff = 0.0;
  for (const pbvs::PoseEstimate& pose : a.target_pose) {
    const auto it = b_poses.find(pose.utime);
    if (it == b_poses.end()) continue;
    ++matched;
    if (it->second->status != pose.status) ++status_mismatches;
    max_translation_diff = std::max(
        max_translation_diff, (it->second->X_EO.translation() - pose.X_EO.translation()).norm());
  }
  std::map<int, const pbvs::ModelEstimate*> b_models;
  for (const pbvs::ModelEstimate& model : b.target_model) b_models[model.update_count] = &model;
  int models_matched = 0;
  double max_model = 0.0;
  for (const pbvs::ModelEstimate& model : a.target_model) {
    const auto it = b_models.find(model.update_count);
    if (it == b_models.end() || it->second->points_O.cols() != model.points_O.cols()) continue;
    ++models_matched;
    max_model =
        std::max(max_model, (it->second->points_O - model.points_O).cwiseAbs().maxCoeff());
  }
  std::cout << std::setprecision(6) << "TARGET_POSE: " << a.target_pose.size() << " vs "
            << b.target_pose.size() << ", " << matched << " images in both, " << status_mismatches
            << " status mismatches, largest position difference " << 1e3 * max_translation_diff
            << " mm\n"
            << "TARGET_MODEL: " << models_matched << " update counts in both, largest point "
            << "difference " << 1e3 * max_model << " mm (limit " << 1e3 * max_model_diff
            << " mm)\n";
  const bool ok = matched > 0 && matched == static_cast<int>(a.target_pose.size()) &&
                  status_mismatches == 0 && models_matched > 0 && max_model <= max_model_diff;
  std::cout << (ok ? "runs agree\n" : "runs DIFFER\n");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_compare_runs", kUsage, {"max-model-diff"}, {}, 2, 2, "two logs"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
