#pragma once
// How far another process's clock is from this host's, measured on receipt: every process
// stamps PBVS_HEALTH with its clock when it sends it, so receipt - utime is the offset plus
// the one-way delay. The minimum over a window is the offset plus the smallest delay (tens
// to hundreds of us on a LAN), the usual estimate when nothing else is exchanged.
//
// Why it matters: stamps cross hosts unconverted. Every measurement is stamped in the clock
// of the host that took it and compared with other hosts' (the estimator interpolates the
// encoders to each exposure time; the gate judges freshness; the driver expires commands),
// so the hosts' clocks must agree (chrony or PTP). This monitor is how an operator learns
// they do not, with the figure. Free of LCM and the clock.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pbvs {

struct ClockOffsetOptions {
  // s; an offset beyond it is reported. The stamp error the driver check allows (2 ms: at
  // the arm's 2 rad/s, 4 mrad, 1.2 mm at the wrist camera's 0.3 m lever).
  double warn_offset_s = 0.002;
  int window = 10;  // messages per source the minimum is taken over (> 0)
  void Validate() const;
};

struct ClockOffset {
  std::string source;  // e.g. "pbvs_tracker pid 812"
  double offset_s = 0.0;  // + : the source's clock is ahead of this host's
  int samples = 0;
};

class ClockOffsetMonitor {
 public:
  explicit ClockOffsetMonitor(const ClockOffsetOptions& options = {});

  // A message from `source` stamped sent_utime in its clock, received at receipt_utime here.
  void Add(const std::string& source, int64_t sent_utime, int64_t receipt_utime);

  // Every source's estimate so far, in source order.
  std::vector<ClockOffset> Offsets() const;
  // The sources whose offset is beyond warn_offset_s with a full window and was not reported
  // yet (each once, until it comes back within): a line each, naming the fix.
  std::vector<std::string> TakeWarnings();

 private:
  struct Source {
    std::deque<int64_t> delays;  // us, receipt - sent, the latest `window`
    bool warned = false;
  };
  static int64_t MinimumOf(const Source& s);

  ClockOffsetOptions options_;
  std::map<std::string, Source> sources_;
};

}  // namespace pbvs
