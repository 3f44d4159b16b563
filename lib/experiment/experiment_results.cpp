#include "experiment/experiment_results.h"

#include "experiment/scenario.h"
#include "target/target_layout.h"

namespace pbvs {

ExperimentResults ResultsFor(const Scenario& scenario, const TargetLayout& layout) {
  ExperimentResults results;
  results.scenario = scenario.name;
  results.description = scenario.description;
  results.trials = scenario.trials;
  results.seed = scenario.seed;
  results.coordinate_names = layout.CoordinateNames();
  return results;
}

}  // namespace pbvs
