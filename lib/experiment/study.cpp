#include "experiment/study.h"

#include <filesystem>
#include <set>

#include "config/yaml_reader.h"

namespace pbvs {
namespace {

bool IsFileNameSafe(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

Study LoadStudy(const std::string& path) {
  const YamlReader reader = YamlReader::FromFile(path);
  reader.RejectUnknownKeys({"name", "description", "base", "trials", "overrides", "variants"});
  Study study;
  study.file = path;
  study.name = reader.GetString("name");
  study.description = reader.GetString("description", "");
  const std::string base_path = reader.GetPath("base");
  std::error_code error;
  if (!std::filesystem::is_regular_file(base_path, error)) {
    reader.Fail("base", "the path of an existing scenario file", "'" + base_path + "'");
  }
  // The study's own overrides apply to every variant, before the variant's.
  const YamlReader base =
      reader.Has("overrides")
          ? YamlReader::FromFile(base_path).WithOverrides(
                reader.Child("overrides"), base_path + " (with the overrides of " + path + ")")
          : YamlReader::FromFile(base_path);
  study.kind = base.GetString("kind", "dekf");
  const bool has_trials = reader.Has("trials");
  const int trials = reader.GetInt("trials", 1);
  if (trials < 1) reader.Fail("trials", "at least 1", std::to_string(trials));
  if (has_trials) study.trials = trials;
  std::set<std::string> names;
  const std::vector<YamlReader> variants = reader.Sequence("variants");
  if (variants.empty()) reader.Fail("variants", "at least one variant", "none");
  for (const YamlReader& entry : variants) {
    entry.RejectUnknownKeys({"name", "description", "overrides"});
    StudyVariant variant;
    variant.name = entry.GetString("name");
    if (!IsFileNameSafe(variant.name)) {
      entry.Fail("name", "letters, digits, '_', '-' or '.' (it names output files)",
                 "'" + variant.name + "'");
    }
    if (!names.insert(variant.name).second) {
      entry.Fail("name", "a name no other variant has", "'" + variant.name + "' twice");
    }
    variant.description = entry.GetString("description", "");
    const std::string source = base_path + " (variant " + variant.name + " of " + path + ")";
    variant.config =
        entry.Has("overrides") ? base.WithOverrides(entry.Child("overrides"), source) : base;
    if (study.kind != "closed_loop") variant.scenario = LoadScenario(*variant.config);
    variant.scenario.file = source;
    variant.scenario.name = variant.name;
    if (!variant.description.empty()) variant.scenario.description = variant.description;
    if (has_trials) variant.scenario.trials = trials;
    study.variants.push_back(std::move(variant));
  }
  return study;
}

}  // namespace pbvs
