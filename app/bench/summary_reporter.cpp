#include "bench/summary_reporter.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "bench/stage_targets.h"

namespace pbvs::bench {
namespace {

std::string NameOf(const benchmark::BenchmarkReporter::Run& run) {
  const std::string& args = run.run_name.args;
  return run.run_name.function_name + (args.empty() ? "" : "/" + args);
}

double Median(std::vector<double> values) {
  if (values.empty()) return -1.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double Seconds(double value, benchmark::TimeUnit unit) {
  return value / benchmark::GetTimeUnitMultiplier(unit);
}

}  // namespace

void SummaryReporter::ReportRuns(const std::vector<Run>& runs) {
  std::vector<Run> shown;
  for (const Run& run : runs) {
    Times& times = times_[NameOf(run)];
    if (run.error_occurred) {
      times.error = run.error_message;
      shown.push_back(run);
      continue;
    }
    const double real = Seconds(run.GetAdjustedRealTime(), run.time_unit);
    const double cpu = Seconds(run.GetAdjustedCPUTime(), run.time_unit);
    const bool iteration = run.run_type == Run::RT_Iteration;
    const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
    if (iteration) {
      times.real_s.push_back(real);
      times.cpu_s.push_back(cpu);
    } else if (median) {
      times.median_real_s = real;
      times.median_cpu_s = cpu;
    }
    // Repetitions are summarised by their median; a single run stands for itself.
    if (!(median || (iteration && run.repetitions <= 1))) continue;
    Run line = run;
    const StageTarget* target = FindStageTarget(NameOf(run));
    const std::string text =
        target && target->target_s ? "target " + FormatTarget(*target, false) : "no target";
    line.report_label = line.report_label.empty() ? text : line.report_label + ", " + text;
    shown.push_back(line);
  }
  if (!shown.empty()) benchmark::ConsoleReporter::ReportRuns(shown);
}

void SummaryReporter::Finalize() {
  std::ostream& out = GetOutputStream();
  // Met means the wall time: the budget is latency. On a loaded machine it includes waiting
  // for a core, which the CPU column (the whole process, renderer threads included) omits.
  out << "\n| stage | median (wall) | median (CPU) | target | met (wall) |\n"
      << "|---|---|---|---|---|\n";
  for (const StageTarget& target : StageTargets()) {
    const auto it = times_.find(target.benchmark);
    if (it == times_.end()) continue;  // filtered out of this run
    const Times& times = it->second;
    if (!times.error.empty()) {
      out << "| " << target.stage << " | error: " << times.error << " | | "
          << FormatTarget(target, true) << " | no |\n";
      continue;
    }
    const double real = times.median_real_s >= 0.0 ? times.median_real_s : Median(times.real_s);
    const double cpu = times.median_cpu_s >= 0.0 ? times.median_cpu_s : Median(times.cpu_s);
    const std::string met = !target.target_s ? "-" : (real <= *target.target_s ? "yes" : "NO");
    out << "| " << target.stage << " | " << FormatSeconds(real) << " | " << FormatSeconds(cpu)
        << " | " << FormatTarget(target, true) << " | " << met << " |\n";
  }
  for (const auto& [name, times] : times_) {
    if (FindStageTarget(name) == nullptr) {
      out << "(" << name << " has no entry in app/bench/stage_targets.cpp)\n";
    }
  }
  double load[3] = {0.0, 0.0, 0.0};
  if (getloadavg(load, 3) == 3) {
    char text[96];
    std::snprintf(text, sizeof(text), "load average at the end: %.2f, %.2f, %.2f\n", load[0],
                  load[1], load[2]);
    out << text;
  }
  benchmark::ConsoleReporter::Finalize();
}

}  // namespace pbvs::bench
