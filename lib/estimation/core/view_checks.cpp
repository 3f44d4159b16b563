#include "estimation/core/view_checks.h"

#include <sstream>
#include <stdexcept>

namespace pbvs {

void CheckView(const std::string& who, const TargetLayout& layout, const View& view, bool has_frame,
               int64_t last_utime) {
  const int p = layout.num_points();
  if (view.uv_px.cols() != p || static_cast<int>(view.found.size()) != p) {
    std::ostringstream msg;
    msg << who << ": expected " << p << " features per frame, received " << view.uv_px.cols()
        << " positions and " << view.found.size() << " flags";
    throw std::invalid_argument(msg.str());
  }
  if (!view.X_BE.matrix().allFinite()) {
    throw std::invalid_argument(who + ": expected a finite X_BE, received NaN or infinity");
  }
  if (has_frame && view.utime <= last_utime) {
    std::ostringstream msg;
    msg << who << ": expected frames in time order, received utime " << view.utime << " after "
        << last_utime;
    throw std::invalid_argument(msg.str());
  }
}

void CheckStartView(const std::string& who, const View& view, bool has_frame, int64_t last_utime) {
  if (has_frame && view.utime <= last_utime) {
    std::ostringstream msg;
    msg << who << ": expected a start view after utime " << last_utime << ", received utime "
        << view.utime;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace pbvs
