#pragma once
// One-line descriptions of the estimator node's state, for the process's periodic status
// line and the replay summary.

#include <string>

#include "estimator_node/estimator_bus.h"

namespace pbvs {

// "status TRACKING, model v9 (8 updates, converged); frames 600 received, 598 processed, ..."
std::string DescribeEstimatorBus(const EstimatorBus& bus);

}  // namespace pbvs
