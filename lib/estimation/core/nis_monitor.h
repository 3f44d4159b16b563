#pragma once
// Whether the model EKF's innovations are consistent with the pixel noise the estimator was
// configured with (issue: consistency by derivation). Over the last `window` model updates,
// the summed normalised innovation squared is chi-square with the summed dof if R_k is
// right (the updates are independent: each view enters one pair). Above its upper quantile,
// the innovations are larger than the configured noise explains: the covariance, and the
// `converged` it decides, would be overconfident, so the estimator withholds `converged`
// and says so. Below its lower quantile the filter is only underconfident (a configured
// inflation, or noise overstated): said, but nothing is withheld.

#include <deque>
#include <string>

namespace pbvs {

struct NisMonitorOptions {
  int window = 30;              // model updates judged together; 0: the monitor is off
  // Probability that consistent innovations read as too large (and as too small).
  double false_alarm = 1e-3;
  // Throws std::invalid_argument naming the field, what was expected and what was received.
  void Validate() const;
};

class NisMonitor {
 public:
  explicit NisMonitor(const NisMonitorOptions& options);

  void Reset();
  // One model update's NIS and dof; a non-finite NIS or dof < 1 counts as too large.
  void Add(double nis, int dof);

  bool full() const { return options_.window > 0 && static_cast<int>(updates_.size()) >= options_.window; }
  // The window is full and its NIS above chi-square(sum of dof)'s 1 - false_alarm quantile.
  bool too_large() const;
  // ... or below its false_alarm quantile.
  bool too_small() const;
  // Summed NIS over summed dof of the window (NaN while empty).
  double nis_per_dof() const;
  // "" while consistent (or not yet judged); else a sentence for an operator that names the
  // window's NIS/dof, its band and the pixel noise it points at (configured_pixel_std times
  // sqrt(NIS/dof), the scale at which the innovations would be consistent).
  std::string Describe(double configured_pixel_std) const;

 private:
  struct Entry {
    double nis;
    int dof;
    bool bad;  // not finite (counted as too large while in the window)
  };
  double Quantile(bool upper) const;

  NisMonitorOptions options_;
  double z_ = 0.0;  // the normal quantile of 1 - false_alarm, once (model_converged asks every frame)
  std::deque<Entry> updates_;
  double nis_sum_ = 0.0;
  int dof_sum_ = 0;
  int bad_ = 0;  // non-finite entries in the window
};

}  // namespace pbvs
