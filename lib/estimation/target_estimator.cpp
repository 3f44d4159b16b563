#include "estimation/target_estimator.h"

namespace pbvs {

const char* ToString(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kInitialising:
      return "INITIALISING";
    case EstimatorStatus::kTracking:
      return "TRACKING";
    case EstimatorStatus::kLost:
      return "LOST";
  }
  return "UNKNOWN";
}

}  // namespace pbvs
