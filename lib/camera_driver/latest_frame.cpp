#include "camera_driver/latest_frame.h"

#include <chrono>

namespace pbvs {

bool LatestFrame::Put(CapturedAt frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!overwrite_) changed_.wait(lock, [&] { return !slot_ || closed_; });
  if (closed_) return false;
  if (slot_) ++overwritten_;
  slot_ = std::move(frame);
  changed_.notify_all();
  return true;
}

void LatestFrame::Close(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!closed_) close_reason_ = why;
  closed_ = true;
  changed_.notify_all();
}

std::optional<CapturedAt> LatestFrame::Take(int64_t timeout_us) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, std::chrono::microseconds(timeout_us),
                    [&] { return slot_.has_value() || closed_; });
  if (!slot_) return std::nullopt;
  std::optional<CapturedAt> out = std::move(slot_);
  slot_.reset();
  changed_.notify_all();
  return out;
}

bool LatestFrame::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

std::string LatestFrame::close_reason() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return close_reason_;
}

int64_t LatestFrame::overwritten() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return overwritten_;
}

}  // namespace pbvs
