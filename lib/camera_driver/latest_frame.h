#pragma once
// The hand-over between the capture thread and the publisher. A live camera overwrites the
// slot: only the newest frame is ever published, so no stale frame buffered by a slow
// consumer reaches the bus, and every frame overwritten unpublished is counted. A recording
// waits instead: every frame is published, at the playback rate.

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "camera_driver/frame_source.h"

namespace pbvs {

struct CapturedAt {
  CapturedFrame frame;
  int64_t bus_utime = 0;     // us, the bus clock when the frame was received
  int64_t monotonic_us = 0;  // us, CLOCK_MONOTONIC read right after
};

class LatestFrame {
 public:
  explicit LatestFrame(bool overwrite) : overwrite_(overwrite) {}

  // The capture side. With overwrite, replaces an unpublished frame (counted); else waits
  // until the slot is free or Close() is called (then returns false).
  bool Put(CapturedAt frame);
  // The source ended (why empty) or failed (why says how): Take() then returns nullopt once
  // the slot is empty.
  void Close(const std::string& why);

  // The publisher side: the frame in the slot, waiting up to timeout_us for one. nullopt
  // on timeout or once closed and empty (closed() then tells which).
  std::optional<CapturedAt> Take(int64_t timeout_us);
  bool closed() const;
  std::string close_reason() const;
  int64_t overwritten() const;

 private:
  const bool overwrite_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<CapturedAt> slot_;
  bool closed_ = false;
  std::string close_reason_;
  int64_t overwritten_ = 0;
};

}  // namespace pbvs
