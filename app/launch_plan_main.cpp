// pbvs_launch_plan: reads a closed-loop scenario (config/scenarios/<name>.yaml, kind
// closed_loop) for sim/launch.sh, checks that every config file it names exists and is valid
// YAML, and prints them as shell assignments. Fails, naming the file and key, before the
// launcher starts anything.

#include <filesystem>
#include <iostream>

#include "config/command_line.h"
#include "runtime/process.h"
#include "config/yaml_reader.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_launch_plan --config-dir DIR --scenario NAME

Prints PBVS_<PROCESS>_CONFIG=<file> lines and PBVS_DURATION for sim/launch.sh.
)";

// The processes of a closed-loop scenario and the key naming each one's config file.
const char* const kProcessKeys[] = {"robot_sim", "camera_sim", "tracker", "estimator",
                                    "controller"};

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

int Run(const pbvs::CommandLine& cli) {
  if (!cli.Has("config-dir") || !cli.Has("scenario")) {
    std::cerr << "pbvs_launch_plan: expected --config-dir and --scenario\n\n" << kUsage;
    return 2;
  }
  const std::filesystem::path config_dir = cli.Get("config-dir", "");
  const std::string name = cli.Get("scenario", "");
  const std::filesystem::path file = config_dir / "scenarios" / (name + ".yaml");
  if (!std::filesystem::is_regular_file(file)) {
    std::string known;
    if (std::filesystem::is_directory(config_dir / "scenarios")) {
      for (const auto& entry : std::filesystem::directory_iterator(config_dir / "scenarios")) {
        if (entry.path().extension() != ".yaml") continue;
        const pbvs::YamlReader candidate = pbvs::YamlReader::FromFile(entry.path().string());
        if (candidate.GetString("kind", "") == "closed_loop") {
          known += " " + entry.path().stem().string();
        }
      }
    }
    std::cerr << "pbvs_launch_plan: unknown scenario '" << name << "': expected one of"
              << (known.empty() ? " (none found)" : known) << " in "
              << (config_dir / "scenarios").string() << "\n";
    return 1;
  }
  const pbvs::YamlReader scenario = pbvs::YamlReader::FromFile(file.string());
  // in_process: the in-process runner's section (pbvs_experiment), not the launcher's.
  std::vector<std::string> known = {"name", "description", "kind", "duration", "in_process"};
  for (const char* key : kProcessKeys) known.push_back(key);
  scenario.RejectUnknownKeys(known);
  const std::string kind = scenario.GetString("kind");
  if (kind != "closed_loop") {
    scenario.Fail("kind", "'closed_loop' (a scenario for the launcher)", "'" + kind + "'");
  }
  const double duration = scenario.GetDouble("duration", 60.0);
  if (!(duration > 0.0)) scenario.Fail("duration", "a time > 0 s", std::to_string(duration));
  std::cout << "PBVS_SCENARIO_FILE=" << ShellQuote(file.string()) << "\n";
  std::cout << "PBVS_DURATION=" << duration << "\n";
  for (const char* key : kProcessKeys) {
    const std::string path = scenario.GetPath(key);
    // Parses it: a missing file or broken YAML stops the launch here, named.
    try {
      pbvs::YamlReader::FromFile(path);
    } catch (const pbvs::ConfigError& e) {
      scenario.Fail(key, "a readable YAML config file", e.what());
    }
    std::string variable = key;
    for (char& c : variable) c = static_cast<char>(std::toupper(c));
    std::cout << "PBVS_" << variable << "_CONFIG=" << ShellQuote(path) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_launch_plan", kUsage, {"config-dir", "scenario"}, {}, 0, 0, "no positional arguments"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
