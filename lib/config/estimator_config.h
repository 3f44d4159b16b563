#pragma once
// Loads config/estimator.yaml into EstimatorOptions (every key optional; the
// defaults are those of the option structs).

#include <string>

#include "config/yaml_reader.h"
#include "estimation/estimator_options.h"

namespace pbvs {

EstimatorOptions LoadEstimatorOptions(const std::string& path);
EstimatorOptions LoadEstimatorOptions(const YamlReader& reader);

// The options as YAML, for the start-up echo of every process.
std::string EstimatorOptionsToYaml(const EstimatorOptions& options);

}  // namespace pbvs
