// pbvs_experiment: the offline experiment runner (in-process, simulated time, no rendering).
// Runs a scenario of config/scenarios/ and prints the paper's tables as Markdown.

#include <fstream>
#include <iostream>

#include "config/command_line.h"
#include "config/estimator_config.h"
#include "config/yaml_reader.h"
#include "experiment/dekf_experiment.h"
#include "experiment/report.h"
#include "experiment/scenario.h"
#include "experiment/scenario_lookup.h"
#include "experiment/two_view_experiment.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_experiment SCENARIO [options]

SCENARIO is a scenario file, or the name of one in config/scenarios/ (e.g. paper_dekf,
paper_table1, paper_table2).

options:
  --trials N     Monte Carlo trials (default: the scenario's), seeds seed..seed+N-1
  --seed S       first seed (default: the scenario's)
  --json FILE    write the results as JSON (schema in README.md)
  --csv FILE     write the model error against time as CSV (decoupled-EKF scenarios)
  --quiet        no progress lines on stderr
  --help         this text
)";

void WriteFile(const std::string& path, const pbvs::ExperimentResults& results, bool json) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  if (json) {
    pbvs::WriteJsonReport(results, out);
  } else {
    pbvs::WriteHistoryCsv(results, out);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const pbvs::CommandLine cli(argc, argv, {"trials", "seed", "json", "csv"}, {"quiet", "help"});
    if (cli.Has("help")) {
      std::cout << kUsage;
      return 0;
    }
    if (cli.positional().size() != 1) {
      std::cerr << "pbvs_experiment: expected one scenario, received "
                << cli.positional().size() << " arguments\n\n" << kUsage;
      return 2;
    }
    const bool quiet = cli.Has("quiet");
    pbvs::Scenario scenario = pbvs::LoadScenario(pbvs::FindScenarioFile(cli.positional()[0]));
    scenario.trials = cli.GetInt("trials", scenario.trials, 1);
    scenario.seed = static_cast<uint64_t>(cli.GetInt("seed", static_cast<int>(scenario.seed), 0));
    std::cerr << "pbvs_experiment: scenario '" << scenario.name << "' from " << scenario.file
              << ", " << scenario.trials << " trials from seed " << scenario.seed << ", "
              << scenario.target.labels.size() << " features, pixel noise "
              << scenario.pixel_noise_std << " px, encoder step " << scenario.encoder_resolution
              << " rad\n";
    if (!quiet) std::cerr << "estimator options:\n" << pbvs::EstimatorOptionsToYaml(scenario.estimator);
    const int report_every = std::max(1, scenario.trials / 10);
    auto progress = [&](int done, int total) {
      if (!quiet && (done % report_every == 0 || done == total)) {
        std::cerr << "  trial " << done << "/" << total << "\n";
      }
    };
    const pbvs::ExperimentResults results =
        scenario.kind == pbvs::ScenarioKind::kTwoView
            ? pbvs::RunTwoViewExperiment(scenario, progress)
            : pbvs::RunDecoupledEkfExperiment(scenario, progress);
    pbvs::WriteMarkdownReport(results, std::cout);
    if (cli.Has("json")) WriteFile(cli.Get("json", ""), results, true);
    if (cli.Has("csv")) WriteFile(cli.Get("csv", ""), results, false);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pbvs_experiment: " << e.what() << "\n";
    return 1;
  }
}
