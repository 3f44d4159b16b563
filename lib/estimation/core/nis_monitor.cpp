#include "estimation/core/nis_monitor.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "geometry/chi_square.h"

namespace pbvs {
namespace {

// z with P(N(0,1) > z) = p, by bisection on erfc (p in (0, 0.5): z in [0, 40)).
double UpperNormalQuantile(double p) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

void NisMonitorOptions::Validate() const {
  if (window < 0) {
    throw std::invalid_argument("NIS monitor: window: expected a number of model updates >= 0 "
                                "(0: off), received " + std::to_string(window));
  }
  if (!(false_alarm > 0.0 && false_alarm < 0.5)) {
    std::ostringstream msg;
    msg << "NIS monitor: false_alarm: expected a probability in (0, 0.5), received "
        << false_alarm;
    throw std::invalid_argument(msg.str());
  }
}

NisMonitor::NisMonitor(const NisMonitorOptions& options) : options_(options) {
  options_.Validate();
  z_ = UpperNormalQuantile(options_.false_alarm);
}

void NisMonitor::Reset() {
  updates_.clear();
  nis_sum_ = 0.0;
  dof_sum_ = 0;
  bad_ = 0;
}

void NisMonitor::Add(double nis, int dof) {
  if (options_.window == 0) return;
  const bool bad = !std::isfinite(nis) || nis < 0.0 || dof < 1;
  const Entry entry{bad ? 0.0 : nis, bad ? 1 : dof, bad};
  updates_.push_back(entry);
  nis_sum_ += entry.nis;
  dof_sum_ += entry.dof;
  bad_ += entry.bad ? 1 : 0;
  while (static_cast<int>(updates_.size()) > options_.window) {
    nis_sum_ -= updates_.front().nis;
    dof_sum_ -= updates_.front().dof;
    bad_ -= updates_.front().bad ? 1 : 0;
    updates_.pop_front();
  }
}

double NisMonitor::Quantile(bool upper) const {
  return ChiSquareQuantile(dof_sum_, upper ? z_ : -z_);
}

bool NisMonitor::too_large() const {
  if (!full()) return false;
  return bad_ > 0 || nis_sum_ > Quantile(true);
}

bool NisMonitor::too_small() const {
  if (!full() || bad_ > 0) return false;
  return nis_sum_ < Quantile(false);
}

double NisMonitor::nis_per_dof() const {
  return dof_sum_ > 0 ? nis_sum_ / dof_sum_ : std::nan("");
}

std::string NisMonitor::Describe(double configured_pixel_std) const {
  if (!too_large() && !too_small()) return "";
  std::ostringstream out;
  out << std::setprecision(3);
  if (bad_ > 0) {
    out << "model innovations not finite in the last " << options_.window
        << " updates: model convergence withheld";
    return out.str();
  }
  const double lower = Quantile(false) / dof_sum_, upper = Quantile(true) / dof_sum_;
  out << "model innovations " << (too_large() ? "too large" : "too small") << " for the "
      << configured_pixel_std << " px pixel noise configured (pose_ekf.pixel_std): NIS/dof "
      << nis_per_dof() << " over the last " << options_.window << " updates, expected in ["
      << lower << ", " << upper << "]; they fit " << configured_pixel_std * std::sqrt(nis_per_dof())
      << " px";
  out << (too_large() ? ": model convergence withheld" : " (the filter is only underconfident)");
  return out.str();
}

}  // namespace pbvs
