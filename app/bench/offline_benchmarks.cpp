// Offline stages, run on a whole recording rather than per frame: the batch bundle
// adjustment (analysis/bundle_adjustment.h), the gold standard the online estimators are
// judged by.

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include "analysis/bundle_adjustment.h"
#include "bench/bench_fixtures.h"

namespace pbvs::bench {
namespace {

// Every view of the 60 s paper_dekf run (1801 views x 5 points), from the true model
// perturbed by +-3 mm per coordinate and the true X_BO by 2 deg about (1, 1, 0) and
// (15, -10, 10) mm: the start a midpoint model and a rough pose would give, roughly.
void BM_BundleAdjustment(benchmark::State& state) {
  const PaperDekfRun& f = PaperDekf();
  std::vector<View> views;
  views.reserve(f.frames.size());
  for (const SimulatedFrame& frame : f.frames) views.push_back(frame.view);
  const TargetLayout& layout = f.simulator->layout();
  Eigen::VectorXd beta = layout.ModelVectorFromPoints(f.simulator->true_points_O());
  for (Eigen::Index i = 0; i < beta.size(); ++i) beta[i] += (i % 2 == 0 ? 0.003 : -0.003);
  const Eigen::Matrix3Xd start_points_O = layout.PointsFromModelVector(beta);
  const Pose start_X_BO =
      f.scenario.X_BO *
      MakePose(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Vector3(1.0, 1.0, 0.0).normalized())
                   .toRotationMatrix(),
               Vector3(0.015, -0.01, 0.01));
  BundleAdjustmentResult result;
  for (auto _ : state) {
    result = AdjustBundle(f.simulator->camera(), layout, f.scenario.camera.X_EC, views,
                          start_points_O, start_X_BO, f.scenario.pixel_noise_std);
    benchmark::DoNotOptimize(result);
  }
  state.counters["views"] = result.num_views;
  state.counters["iterations"] = result.iterations;
  state.counters["rms_px"] = result.rms_px;
}
BENCHMARK(BM_BundleAdjustment)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pbvs::bench
