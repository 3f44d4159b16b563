#pragma once
// The shipped experiment scenarios (config/scenarios/), optionally made noise-free, for the
// experiment tests.

#include <string>

#include "experiment/scenario.h"

namespace pbvs {
namespace test {

inline Scenario ShippedScenario(const std::string& name) {
  return LoadScenario(std::string(PBVS_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
}

// Exact pixels and encoders, `trials` trials.
inline Scenario NoiseFreeScenario(const std::string& name, int trials) {
  Scenario scenario = ShippedScenario(name);
  scenario.pixel_noise_std = 0.0;
  scenario.encoder_resolution = 0.0;
  scenario.trials = trials;
  return scenario;
}

}  // namespace test
}  // namespace pbvs
