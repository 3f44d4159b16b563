#pragma once
// The paper's section V.B: the decoupled EKF from the rough (or midpoint) start while the
// camera moves periodically in a plane parallel to the base, with a pose EKF that is given
// the true ("ideal") model alongside, over Monte Carlo trials.

#include "experiment/experiment_results.h"
#include "experiment/scenario.h"
#include "experiment/two_view_experiment.h"

namespace pbvs {

ExperimentResults RunDecoupledEkfExperiment(const Scenario& scenario,
                                            const ProgressCallback& progress = {});

}  // namespace pbvs
