#pragma once
// Experiment results as the paper's tables (Markdown), as JSON (schema in README.md) and as
// CSV (model error against time).

#include <ostream>

#include "experiment/experiment_results.h"

namespace pbvs {

void WriteMarkdownReport(const ExperimentResults& results, std::ostream& out);
void WriteJsonReport(const ExperimentResults& results, std::ostream& out);
// t_s, mean_rms_mm, p95_rms_mm, then the mean |error| of each coordinate (mm).
void WriteHistoryCsv(const ExperimentResults& results, std::ostream& out);

}  // namespace pbvs
