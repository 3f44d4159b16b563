#pragma once
// The per-frame budget of each pbvs_bench stage: what the benchmark stands for and the time
// it must stay within, or why it has none.

#include <optional>
#include <string>
#include <vector>

namespace pbvs::bench {

struct StageTarget {
  std::string benchmark;           // Google Benchmark name, e.g. "BM_CameraSimFrame/3"
  std::string stage;               // what it measures, for the summary table
  std::optional<double> target_s;  // at most this per call (s); none: see `why_none`
  std::string why_none;            // why the stage has no per-frame budget
};

// Every stage of the suite, in the summary's order.
const std::vector<StageTarget>& StageTargets();
// The entry for `benchmark`, or nullptr.
const StageTarget* FindStageTarget(const std::string& benchmark);

// "1.23 us", "45.6 ms": three significant figures in the unit that suits the value.
std::string FormatSeconds(double seconds);
// "<= 50 us", or "no target" (with_reason: "no target (why)").
std::string FormatTarget(const StageTarget& target, bool with_reason);

}  // namespace pbvs::bench
