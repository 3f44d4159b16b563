#pragma once
// Loads config/estimator.yaml into DecoupledEstimatorOptions (every key optional; the
// defaults are those of the option structs).

#include <string>

#include "config/yaml_reader.h"
#include "estimation/decoupled_estimator.h"

namespace pbvs {

DecoupledEstimatorOptions LoadEstimatorOptions(const std::string& path);
DecoupledEstimatorOptions LoadEstimatorOptions(const YamlReader& reader);

// The options as YAML, for the start-up echo of every process.
std::string EstimatorOptionsToYaml(const DecoupledEstimatorOptions& options);

}  // namespace pbvs
