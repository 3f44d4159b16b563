#include "config/estimator_config.h"

namespace pbvs {

EstimatorOptions LoadEstimatorOptions(const std::string& path) {
  return LoadEstimatorOptions(YamlReader::FromFile(path));
}

EstimatorOptions LoadEstimatorOptions(const YamlReader& reader) {
  EstimatorOptions o;
  ReadYamlFields(reader, &o);
  reader.Check("", "valid estimator options", [&] { o.Validate(); });
  return o;
}

std::string EstimatorOptionsToYaml(const EstimatorOptions& o) { return WriteYamlFields(o); }

}  // namespace pbvs
