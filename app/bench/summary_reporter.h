#pragma once
// pbvs_bench's console output: one line per benchmark (the median of its repetitions when
// there are several, else its single run) with the stage's target beside it, then a
// summary table "stage | median | target | met" in the order of StageTargets().

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace pbvs::bench {

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  SummaryReporter() : benchmark::ConsoleReporter(OO_None) {}
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  struct Times {
    std::vector<double> real_s, cpu_s;  // per repetition, per iteration
    double median_real_s = -1.0;        // the library's median aggregate, if any
    double median_cpu_s = -1.0;
    std::string error;
  };
  std::map<std::string, Times> times_;  // by benchmark name, e.g. "BM_CameraSimFrame/3"
};

}  // namespace pbvs::bench
