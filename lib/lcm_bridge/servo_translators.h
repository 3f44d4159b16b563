#pragma once
// PBVS_STATUS (servo_status_t) <-> ServoStatus. Throws std::invalid_argument("...: expected
// X, received Y") on malformed input; ToLcm refuses to publish what FromLcm would reject.

#include "lcm_bridge/bus_types.h"
#include "pbvs/servo_status_t.hpp"

namespace pbvs {

// Checks: mode a MODE_* constant; every double finite; the two norms >= 0; utime,
// publish_utime >= 0. X_EO_desired uses R_EO = Rz(phi) Ry(theta) Rx(psi).
ServoStatus FromLcm(const servo_status_t& message);
servo_status_t ToLcm(const ServoStatus& status);

}  // namespace pbvs
