#pragma once
// Which frames the model EKF updates on, and with which view pair (docs/decoupled_ekf.md,
// "Model update schedules"). The paper (section IV) updates every N frames on (k-N, k) and
// leaves the N-1 images between unused by the model.

#include <cstdint>
#include <string>

namespace pbvs {

enum class ModelUpdatePairs {
  // Every N frames on (k-N, k), k = N, 2N, ...: the paper. Views 0, N, 2N, ... are used.
  kPaper,
  // Every frame k >= N on (k-N, k): every view enters two pairs, as the later view of
  // (k-N, k) and the earlier of (k, k+N), so measurements N apart share a view.
  kEveryFrame,
  // Frame k >= N on (k-N, k) only when floor(k / N) is odd: frames 0..N-1 pair with
  // N..2N-1, 2N..3N-1 with 3N..4N-1, ...; every view enters exactly one pair.
  kDisjoint,
};

// "paper", "every_frame", "disjoint" (the config spelling).
std::string ModelUpdatePairsName(ModelUpdatePairs pairs);

// Whether frame `frames_since_start` (0 at the view the estimator started from) updates the
// model on the pair (frames_since_start - interval, frames_since_start). interval >= 1.
bool IsModelUpdateFrame(ModelUpdatePairs pairs, int interval, int64_t frames_since_start);

}  // namespace pbvs
