#pragma once
// A Monte Carlo study (config/studies/*.yaml): one base scenario and named variants of it,
// each the base with a few keys overridden (pixel noise, start, motion, target, estimators),
// run one after the other. docs/RESULTS.md is made of its tables and plots.

#include <string>
#include <vector>

#include "experiment/scenario.h"

namespace pbvs {

struct StudyVariant {
  std::string name;  // also its output file names: letters, digits, '_', '-', '.'
  std::string description;
  Scenario scenario;  // the base with the variant's overrides
};

struct Study {
  std::string name;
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
