#pragma once
// The frame checks every online estimator makes before it changes anything, with the same
// messages as the decoupled estimator: p positions and p flags, a finite encoder pose X_BE,
// frames in time order.

#include <cstdint>
#include <string>

#include "estimation/core/view.h"
#include "target/target_layout.h"

namespace pbvs {

// Throws std::invalid_argument, the message starting with `who`, unless `view` holds p
// positions and p flags and a finite X_BE and (has_frame) comes after last_utime.
void CheckView(const std::string& who, const TargetLayout& layout, const View& view, bool has_frame,
               int64_t last_utime);

// Throws std::invalid_argument unless a start view comes after last_utime (has_frame).
void CheckStartView(const std::string& who, const View& view, bool has_frame, int64_t last_utime);

}  // namespace pbvs
