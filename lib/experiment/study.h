#pragma once
// A Monte Carlo study (config/studies/*.yaml): one base scenario and named variants of it,
// each the base with a few keys overridden (pixel noise, start, motion, target, estimators),
// run one after the other. docs/RESULTS.md is made of its tables and plots.

#include <optional>
#include <string>
#include <vector>

#include "config/yaml_reader.h"
#include "experiment/scenario.h"

namespace pbvs {

struct StudyVariant {
  std::string name;  // also its output file names: letters, digits, '_', '-', '.'
  std::string description;
  // The base with the variant's overrides merged in, as YAML (every kind) ...
  std::optional<YamlReader> config;
  // ... and loaded, for the kinds LoadScenario reads (not closed_loop, whose runner loads
  // `config` itself).
  Scenario scenario;
};

struct Study {
  std::string name;
  std::string kind;  // the base scenario's: "two_view", "dekf" or "closed_loop"
  int trials = 0;    // the study's own trials for every variant, 0 if it sets none
  std::string description;
  std::string file;
  std::vector<StudyVariant> variants;
};

// Keys: name, description, base (a scenario file, relative to the study), trials (optional,
// for every variant), overrides (optional, for every variant), variants: [{name,
// description, overrides: {scenario keys}}]. The
// overrides are merged into the base scenario's YAML, so relative paths in them resolve
// against the base scenario's directory. Throws ConfigError naming the file, the key (for a
// variant's own keys, "<study> (variant <name>)"), expected and received.
Study LoadStudy(const std::string& path);

}  // namespace pbvs
