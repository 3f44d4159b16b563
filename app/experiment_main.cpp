// pbvs_experiment: the offline experiment runner (in-process, simulated time, no rendering).
// Runs a scenario of config/scenarios/ and prints the paper's tables as Markdown.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "sim/closed_loop/closed_loop_experiment.h"
#include "config/command_line.h"
#include "config/estimator_config.h"
#include "config/yaml_reader.h"
#include "experiment/dekf_experiment.h"
#include "experiment/report.h"
#include "experiment/scenario.h"
#include "experiment/scenario_lookup.h"
#include "experiment/scene_study.h"
#include "experiment/study.h"
#include "experiment/study_report.h"
#include "experiment/two_view_experiment.h"
#include "lcm_bridge/bus_names.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_experiment SCENARIO [options]
       pbvs_experiment --study STUDY --out DIR [--trials N] [--seed S] [--quiet]

SCENARIO is a scenario file, or the name of one in config/scenarios/ (e.g. paper_dekf,
paper_table1, paper_table2, closed_loop). A closed_loop scenario (the configs of
sim/launch.sh) runs the whole loop in process: robot sim, estimator and controller with the
camera and tracker replaced by projected, noisy features, in simulated time. STUDY is a study file or the name of one in config/studies/
(e.g. accuracy): every variant of it is run, and DIR gets <variant>.md, <variant>.json,
<variant>_model_rmse.png and summary.md (all variants' tables and one row per variant).

options:
  --trials N     Monte Carlo trials (default: the scenario's), seeds seed..seed+N-1
  --seed S       first seed (default: the scenario's)
  --json FILE    write the results as JSON (schema in README.md)
  --csv FILE     write the model error against time as CSV (decoupled-EKF scenarios)
  --study STUDY  run a study instead of one scenario (needs --out)
  --out DIR      the study's output directory (created if missing)
  --quiet        no progress lines on stderr
  --help         this text
)";

std::ofstream OpenOutput(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  return out;
}

void WriteFile(const std::string& path, const pbvs::ExperimentResults& results, bool json) {
  std::ofstream out = OpenOutput(path);
  if (json) {
    pbvs::WriteJsonReport(results, out);
  } else {
    pbvs::WriteHistoryCsv(results, out);
  }
}

pbvs::ExperimentResults Run(const pbvs::Scenario& scenario, bool quiet) {
  std::cerr << "pbvs_experiment: scenario '" << scenario.name << "' from " << scenario.file << ", "
            << scenario.trials << " trials from seed " << scenario.seed << ", "
            << scenario.target.labels.size() << " features, pixel noise "
            << scenario.pixel_noise_std << " px, encoder step " << scenario.encoder_resolution
            << " rad\n";
  if (!quiet) {
    std::cerr << "estimator options:\n" << pbvs::EstimatorOptionsToYaml(scenario.estimator);
  }
  const int report_every = std::max(1, scenario.trials / 10);
  auto progress = [&](int done, int total) {
    if (!quiet && (done % report_every == 0 || done == total)) {
      std::cerr << "  trial " << done << "/" << total << "\n";
    }
  };
  return scenario.kind == pbvs::ScenarioKind::kTwoView
             ? pbvs::RunTwoViewExperiment(scenario, progress)
             : pbvs::RunDecoupledEkfExperiment(scenario, progress);
}

// A scenario with a scene_distribution: every trial a random scene of its own.
pbvs::SceneStudyResults RunScenes(const pbvs::Scenario& scenario, bool quiet) {
  std::cerr << "pbvs_experiment: scenario '" << scenario.name << "' from " << scenario.file
            << ": " << scenario.trials << " random scenes from seed " << scenario.seed
            << ", pixel noise " << scenario.pixel_noise_std << " px, " << scenario.duration
            << " s each\n";
  const int report_every = std::max(1, scenario.trials / 20);
  int diverged = 0;
  return pbvs::RunSceneStudy(scenario, [&](int done, int total, const pbvs::SceneRecord& scene) {
    diverged += scene.diverged ? 1 : 0;
    if (!quiet && (done % report_every == 0 || done == total)) {
      std::cerr << "  scene " << done << "/" << total << " (" << diverged
                << " diverged so far); last: " << scene.description << ": model RMSE "
                << 1e3 * scene.rmse << " mm, " << scene.ratio << "x the bundle adjustment\n";
    }
  });
}

void WriteScenes(const pbvs::SceneStudyResults& results, const std::string& stem) {
  std::ofstream markdown = OpenOutput(stem + ".md");
  pbvs::WriteSceneStudyMarkdown(results, markdown);
  std::ofstream json = OpenOutput(stem + ".json");
  pbvs::WriteSceneStudyJson(results, json);
  std::ofstream csv = OpenOutput(stem + "_scenes.csv");
  pbvs::WriteSceneStudyCsv(results, csv);
}

// The scenario's kind, read before choosing its loader.
std::string KindOf(const std::string& path) {
  return pbvs::YamlReader::FromFile(path).GetString("kind", "dekf");
}

pbvs::ClosedLoopResults RunClosedLoopScenario(pbvs::ClosedLoopScenario scenario,
                                              const pbvs::CommandLine& cli, bool quiet) {
  scenario.trials = cli.GetInt("trials", scenario.trials, 1);
  scenario.seed = static_cast<uint64_t>(cli.GetInt("seed", static_cast<int>(scenario.seed), 0));
  std::cerr << "pbvs_experiment: closed-loop scenario '" << scenario.name << "' from "
            << scenario.file << ", " << scenario.trials << " runs of " << scenario.setup.duration
            << " s from seed " << scenario.seed << ", pixel noise "
            << scenario.setup.feature_camera.pixel_noise_std << " px"
            << (scenario.random_placement ? ", random placements" : "")
            << (scenario.random_target ? ", random targets" : "") << "\n";
  const int report_every = std::max(1, scenario.trials / 10);
  int converged = 0;
  return pbvs::RunClosedLoopExperiment(
      scenario, [&](int done, int total, const pbvs::ClosedLoopTrial& trial) {
        converged += trial.converged ? 1 : 0;
        if (!quiet && (done % report_every == 0 || done == total)) {
          std::cerr << "  run " << done << "/" << total << ": " << converged
                    << " converged so far; last " << pbvs::ToString(trial.final_mode) << " ("
                    << trial.final_reason << "), " << trial.wall_seconds << " s wall\n";
        }
      });
}

int RunStudy(const pbvs::CommandLine& cli) {
  if (!cli.Has("out")) throw std::runtime_error("--study: expected --out DIR, received none");
  const pbvs::Study study = pbvs::LoadStudy(pbvs::FindStudyFile(cli.Get("study", "")));
  const std::string out_dir = cli.Get("out", "");
  std::filesystem::create_directories(out_dir);
  const bool quiet = cli.Has("quiet");
  if (study.kind == "closed_loop") {
    std::ofstream summary = OpenOutput(out_dir + "/summary.md");
    summary << "# Study " << study.name << "\n\n" << study.description << "\n\n";
    for (size_t v = 0; v < study.variants.size(); ++v) {
      pbvs::ClosedLoopScenario scenario = pbvs::LoadClosedLoopScenario(*study.variants[v].config);
      scenario.name = study.variants[v].name;
      if (!study.variants[v].description.empty()) {
        scenario.description = study.variants[v].description;
      }
      if (study.trials > 0) scenario.trials = study.trials;
      std::cerr << "pbvs_experiment: study '" << study.name << "' variant " << v + 1 << "/"
                << study.variants.size() << "\n";
      const pbvs::ClosedLoopResults results = RunClosedLoopScenario(scenario, cli, quiet);
      const std::string stem = out_dir + "/" + study.variants[v].name;
      std::ofstream markdown = OpenOutput(stem + ".md");
      pbvs::WriteClosedLoopMarkdown(results, markdown);
      std::ofstream json = OpenOutput(stem + ".json");
      pbvs::WriteClosedLoopJson(results, json);
      pbvs::WriteClosedLoopMarkdown(results, summary);
      pbvs::WriteClosedLoopMarkdown(results, std::cout);
    }
    std::cerr << "pbvs_experiment: wrote " << out_dir << "/summary.md and "
              << study.variants.size() << " variants' reports\n";
    return 0;
  }
  std::vector<pbvs::ExperimentResults> all;
  std::vector<pbvs::SceneStudyResults> scene_studies;
  for (size_t v = 0; v < study.variants.size(); ++v) {
    pbvs::Scenario scenario = study.variants[v].scenario;
    scenario.trials = cli.GetInt("trials", scenario.trials, 1);
    scenario.seed = static_cast<uint64_t>(cli.GetInt("seed", static_cast<int>(scenario.seed), 0));
    std::cerr << "pbvs_experiment: study '" << study.name << "' variant " << v + 1 << "/"
              << study.variants.size() << "\n";
    const std::string stem = out_dir + "/" + study.variants[v].name;
    if (scenario.scene_distribution) {
      scenario.name = study.variants[v].name;
      if (!study.variants[v].description.empty()) {
        scenario.description = study.variants[v].description;
      }
      const pbvs::SceneStudyResults scenes = RunScenes(scenario, quiet);
      WriteScenes(scenes, stem);
      pbvs::WriteSceneStudyMarkdown(scenes, std::cout);
      scene_studies.push_back(scenes);
      continue;
    }
    all.push_back(Run(scenario, quiet));
    std::ofstream markdown = OpenOutput(stem + ".md");
    pbvs::WriteMarkdownReport(all.back(), markdown);
    WriteFile(stem + ".json", all.back(), true);
    if (scenario.kind == pbvs::ScenarioKind::kDecoupledEkf) {
      pbvs::WriteModelRmsePlot(all.back(), stem + "_model_rmse.png");
    }
  }
  std::ofstream summary = OpenOutput(out_dir + "/summary.md");
  summary << "# Study " << study.name << "\n\n" << study.description << "\n\n";
  for (const pbvs::SceneStudyResults& scenes : scene_studies) {
    pbvs::WriteSceneStudyMarkdown(scenes, summary);
  }
  if (all.empty()) {
    std::cerr << "pbvs_experiment: wrote " << out_dir << "/summary.md and "
              << scene_studies.size() << " variants' reports (<variant>.md, .json, _scenes.csv)\n";
    return 0;
  }
  pbvs::WriteStudySummary(study, all, summary);
  summary << "\n";
  for (const pbvs::ExperimentResults& results : all) pbvs::WriteMarkdownReport(results, summary);
  pbvs::WriteStudySummary(study, all, std::cout);
  std::cerr << "pbvs_experiment: wrote " << out_dir << "/summary.md and " << all.size()
            << " variants' reports and plots\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const pbvs::CommandLine cli(argc, argv, {"trials", "seed", "json", "csv", "study", "out"},
                                {"quiet", "help"});
    if (cli.Has("help")) {
      std::cout << kUsage;
      return 0;
    }
    if (cli.Has("study")) {
      for (const char* single : {"json", "csv"}) {
        if (cli.Has(single)) {
          std::cerr << "pbvs_experiment: --study writes DIR/<variant>.json itself; expected no --"
                    << single << ", received --" << single << " " << cli.Get(single, "")
                    << "\n\n" << kUsage;
          return 2;
        }
      }
      if (!cli.positional().empty()) {
        std::cerr << "pbvs_experiment: --study takes no scenario, received '"
                  << cli.positional()[0] << "'\n\n" << kUsage;
        return 2;
      }
      return RunStudy(cli);
    }
    if (cli.Has("out")) {
      std::cerr << "pbvs_experiment: --out is the output directory of --study; expected --study "
                   "with it, received --out "
                << cli.Get("out", "") << " alone\n\n" << kUsage;
      return 2;
    }
    if (cli.positional().size() != 1) {
      std::cerr << "pbvs_experiment: expected one scenario, received "
                << cli.positional().size() << " arguments\n\n" << kUsage;
      return 2;
    }
    const std::string path = pbvs::FindScenarioFile(cli.positional()[0]);
    if (KindOf(path) == "closed_loop") {
      if (cli.Has("csv")) {
        std::cerr << "pbvs_experiment: a closed_loop scenario writes no CSV; expected --json "
                     "only, received --csv\n";
        return 2;
      }
      const pbvs::ClosedLoopResults results =
          RunClosedLoopScenario(pbvs::LoadClosedLoopScenario(path), cli, cli.Has("quiet"));
      pbvs::WriteClosedLoopMarkdown(results, std::cout);
      if (cli.Has("json")) {
        std::ofstream json = OpenOutput(cli.Get("json", ""));
        pbvs::WriteClosedLoopJson(results, json);
      }
      return 0;
    }
    pbvs::Scenario scenario = pbvs::LoadScenario(path);
    scenario.trials = cli.GetInt("trials", scenario.trials, 1);
    scenario.seed = static_cast<uint64_t>(cli.GetInt("seed", static_cast<int>(scenario.seed), 0));
    if (scenario.scene_distribution) {
      const pbvs::SceneStudyResults scenes = RunScenes(scenario, cli.Has("quiet"));
      pbvs::WriteSceneStudyMarkdown(scenes, std::cout);
      if (cli.Has("json")) {
        std::ofstream json = OpenOutput(cli.Get("json", ""));
        pbvs::WriteSceneStudyJson(scenes, json);
      }
      if (cli.Has("csv")) {
        std::ofstream csv = OpenOutput(cli.Get("csv", ""));
        pbvs::WriteSceneStudyCsv(scenes, csv);
      }
      return 0;
    }
    const pbvs::ExperimentResults results = Run(scenario, cli.Has("quiet"));
    pbvs::WriteMarkdownReport(results, std::cout);
    if (cli.Has("json")) WriteFile(cli.Get("json", ""), results, true);
    if (cli.Has("csv")) WriteFile(cli.Get("csv", ""), results, false);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pbvs_experiment: " << e.what() << "\n";
    return 1;
  }
}
