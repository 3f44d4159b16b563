// pbvs_evaluate: compares a recorded closed-loop run with SIM_TRUTH. Prints the summary
// (model errors in the paper's table layout, convergence, servo error, latency, channels),
// writes CSV and PNG plots into the output directory, and optionally JSON.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "evaluation/bus_log.h"
#include "evaluation/run_evaluation.h"
#include "evaluation/run_report.h"
#include "runtime/process.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_evaluate LOG [--out DIR] [--json FILE] [--quiet]

Compares a recorded run (lcm-logger) with SIM_TRUTH. Writes into DIR (default: the log's
directory) model_error.csv/png, pose_error.csv/png, servo_error.csv/png, latency.csv,
latency_histogram.png, report.md (the summary with the plots) and report.html (the same as
one self-contained page), and prints the summary: the figures, the controller's states with
their times and reasons, the HOLDs, the model updates and skips, the channels. --json FILE
writes the figures as JSON.
)";

int Run(const pbvs::CommandLine& cli) {
  const std::filesystem::path log_path = cli.positional()[0];
  const std::filesystem::path out_dir =
      cli.Get("out", log_path.has_parent_path() ? log_path.parent_path().string() : ".");
  std::filesystem::create_directories(out_dir);
  const pbvs::RunEvaluation run = pbvs::EvaluateRun(pbvs::ReadBusLog(log_path.string()));
  const std::vector<std::string> plots = pbvs::WriteRunSeries(run, out_dir);
  pbvs::WriteRunSummary(run, log_path.string(), plots, std::cout);
  const std::vector<std::string> reports =
      pbvs::WriteRunReportFiles(run, log_path.string(), plots, out_dir);
  std::cout << "\nreport: " << reports[0] << " and " << reports[1]
            << " (one page, the plots embedded)\n";
  if (cli.Has("json")) {
    const std::string path = cli.Get("json", "");
    std::ofstream json(path);
    if (!json) throw std::runtime_error("cannot write '" + path + "'");
    pbvs::WriteRunJson(run, json);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_evaluate", kUsage, {"out", "json"}, {"quiet"}, 1, 1, "one log file"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
