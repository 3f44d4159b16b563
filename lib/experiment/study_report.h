#pragma once
// The outputs of a Monte Carlo study: a plot of every estimator's model error against time
// per variant, and one summary table with a row per variant.

#include <ostream>
#include <string>
#include <vector>

#include "experiment/experiment_results.h"
#include "experiment/study.h"

namespace pbvs {

// Every online estimator's RMSE over trials of the model RMS against time (mm, log axis),
// with the RMS of sqrt(CRLB) over all the run's images (the end's bound) as a line. Throws std::runtime_error if it
// cannot write `path`.
void WriteModelRmsePlot(const ExperimentResults& results, const std::string& path);

// One row per variant: each estimator's final model RMSE (mm) and divergence rate, and the
// primary estimator's ratios to sqrt(CRLB) and to the bundle adjustment.
void WriteStudySummary(const Study& study, const std::vector<ExperimentResults>& results,
                       std::ostream& out);

}  // namespace pbvs
