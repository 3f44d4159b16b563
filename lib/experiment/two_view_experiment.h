#pragma once
// The paper's section V.A (Tables 1 and 2): the midpoint method on views k = 1, 2 against the
// rough method on view k = 2, over Monte Carlo trials of pixel noise.

#include <functional>

#include "experiment/experiment_results.h"
#include "experiment/scenario.h"

namespace pbvs {

// progress(trial_done, trials) is called after each trial.
using ProgressCallback = std::function<void(int, int)>;

ExperimentResults RunTwoViewExperiment(const Scenario& scenario,
                                       const ProgressCallback& progress = {});

}  // namespace pbvs
