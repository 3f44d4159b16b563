#include "experiment/two_view_experiment.h"

#include <chrono>
#include <random>

#include "estimation/core/model_measurement.h"
#include "estimation/init/rough_estimator.h"
#include "metrics/error_metrics.h"
#include "experiment/view_simulator.h"
#include "target/target_frame.h"

namespace pbvs {

ExperimentResults RunTwoViewExperiment(const Scenario& scenario,
                                       const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const ViewSimulator simulator(scenario);
  const TargetLayout& layout = simulator.layout();
  const JointVector q1 = simulator.SolveView(scenario.views[0], scenario.robot.home_position);
  const JointVector q2 = simulator.SolveView(scenario.views[1], q1);

  ExperimentResults results = ResultsFor(scenario, layout);
  MethodTrials midpoint("midpoint"), rough("rough");
  for (int trial = 0; trial < scenario.trials; ++trial) {
    std::mt19937_64 rng(scenario.seed + static_cast<uint64_t>(trial));
    const SimulatedFrame view1 = simulator.Simulate(0, q1, &rng);
    const SimulatedFrame view2 = simulator.Simulate(1, q2, &rng);

    // Midpoint (eq. 3-9) on the pair; no parallax threshold: the table shows what it gives.
    ModelMeasurement measurement;
    ModelSkip skip;
    if (BuildModelMeasurement(simulator.camera(), layout, scenario.camera.X_EC, view1.view,
                              view2.view, {scenario.estimator.pose_ekf.pixel_std, 0.0},
                              &measurement, &skip) &&
        measurement.point_indices.size() + 1 == static_cast<size_t>(layout.num_points())) {
      const TargetFrame frame = EstablishTargetFrame(layout, measurement.points_E);
      midpoint.model_errors.push_back(
          ModelCoordinateErrors(layout, frame.points_O, simulator.true_points_O()));
      midpoint.pose_errors.push_back(PoseVectorErrors(frame.X_AO, view2.X_EO_true));
    } else {
      ++midpoint.failures;
    }

    // Rough (section III) on view k = 2 alone.
    try {
      for (const bool found : view2.view.found) {
        if (!found) throw std::domain_error("a feature is outside the image");
      }
      const Pose X_BC = view2.view.X_BE * scenario.camera.X_EC;
      const double depth = TablePlaneDepth(X_BC, scenario.estimator.target_plane_height);
      const RoughEstimate estimate =
          EstimateRough(simulator.camera(), layout, view2.view.uv_px, scenario.camera.X_EC,
                        depth, scenario.estimator.rough);
      rough.model_errors.push_back(
          ModelCoordinateErrors(layout, estimate.points_O, simulator.true_points_O()));
      rough.pose_errors.push_back(PoseVectorErrors(estimate.X_EO, view2.X_EO_true));
    } catch (const std::exception&) {
      ++rough.failures;
    }
    if (progress) progress(trial + 1, scenario.trials);
  }
  results.methods = {midpoint, rough};
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

}  // namespace pbvs
