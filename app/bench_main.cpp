// pbvs_bench: Google Benchmark suite of every per-frame stage (app/bench/): the camera sim's
// render, the trackers, the estimator frame and its pose-EKF step, the controller step, and
// the model-EKF update, midpoint and rough estimation it runs less often. Each stage is
// printed with its target (app/bench/stage_targets.cpp), then a summary table. Runs 3
// repetitions and reports their median unless --benchmark_repetitions says otherwise; the
// other --benchmark_* flags work as usual.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>
#include <vector>

#include "bench/summary_reporter.h"

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  static char default_repetitions[] = "--benchmark_repetitions=3";
  const bool repetitions_given = std::any_of(args.begin(), args.end(), [](const char* arg) {
    return std::strncmp(arg, "--benchmark_repetitions", 23) == 0;
  });
  if (!repetitions_given) args.insert(args.begin() + 1, default_repetitions);
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 2;
  try {
    pbvs::bench::SummaryReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } catch (const std::exception& e) {
    std::cerr << "pbvs_bench: " << e.what() << "\n";
    return 1;
  }
  benchmark::Shutdown();
  return 0;
}
