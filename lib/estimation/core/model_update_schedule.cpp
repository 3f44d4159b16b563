#include "estimation/core/model_update_schedule.h"

#include <sstream>
#include <stdexcept>

namespace pbvs {

std::string ModelUpdatePairsName(ModelUpdatePairs pairs) {
  switch (pairs) {
    case ModelUpdatePairs::kPaper:
      return "paper";
    case ModelUpdatePairs::kEveryFrame:
      return "every_frame";
    case ModelUpdatePairs::kDisjoint:
      return "disjoint";
  }
  return "unknown";
}

bool IsModelUpdateFrame(ModelUpdatePairs pairs, int interval, int64_t frames_since_start) {
  if (interval < 1) {
    std::ostringstream msg;
    msg << "model update schedule: expected an interval >= 1 frame, received " << interval;
    throw std::invalid_argument(msg.str());
  }
  // Before frame N there is no view N frames back.
  if (frames_since_start < interval) return false;
  switch (pairs) {
    case ModelUpdatePairs::kPaper:
      return frames_since_start % interval == 0;
    case ModelUpdatePairs::kEveryFrame:
      return true;
    case ModelUpdatePairs::kDisjoint:
      return (frames_since_start / interval) % 2 == 1;
  }
  return false;
}

}  // namespace pbvs
