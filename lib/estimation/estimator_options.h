#pragma once
// The options of the online estimators, one struct for all of them: the decoupled EKF reads
// every field, a baseline those it shares with it (its start, its pose EKF's noise and gate,
// the lost timeout; estimator_factory.h). Loaded from estimator.yaml by
// config/estimator_config.h.

#include "estimation/init/estimator_start.h"
#include "estimation/init/rough_estimator.h"
#include "estimation/core/model_ekf.h"
#include "estimation/core/model_update_schedule.h"
#include "estimation/core/nis_monitor.h"
#include "estimation/core/pose_ekf.h"

namespace pbvs {

struct EstimatorOptions {
  InitializationMethod initialization = InitializationMethod::kRough;
  double target_plane_height = 0.0;  // m, z_B of the plane the rough method assumes (a1)
  RoughEstimatorOptions rough;
  PoseEkfOptions pose_ekf;
  ModelEkfOptions model_ekf;
  int model_update_interval = 60;             // N: the paper's 60 samples at 30 Hz
  // Which view pairs the model EKF updates on (model_update_schedule.h): the paper's one
  // every N frames, or one every frame, or every view in exactly one pair.
  ModelUpdatePairs model_update_pairs = ModelUpdatePairs::kPaper;
  // kEveryFrame: each view enters two pairs, so R_k is multiplied by this (>= 1) to allow
  // for the correlation the filter does not model (docs/decoupled_ekf.md).
  double overlapping_pairs_noise_scale = 2.0;
  // kPaper: a scheduled update whose pair is skipped (a feature out of view, too little
  // parallax) is tried again on the next frames' pairs (k'-N, k') until one succeeds or the
  // next scheduled frame comes. Off: the paper, which then waits N frames; with a periodic
  // motion of period 2N that can be the same unusable pair forever (docs/RESULTS.md). With
  // model_ekf.estimate_target_pose a pair missing some features may update the rest, but a
  // retried one waits up to N/2 frames for a pair with every feature first.
  bool retry_skipped_updates = true;
  double min_parallax_deg = 2.0;              // skip model updates on pairs below this
  double init_min_parallax_deg = 5.0;         // midpoint initialisation waits for this
  double rough_initial_model_std = 0.02;      // m, prior std of each coordinate after rough
  double midpoint_initial_model_std = 0.003;  // m, after midpoint
  double model_converged_std = 0.0005;        // m, largest coordinate std called converged
  // s without an update before LOST; a LOST estimate re-acquires its pose with the kept
  // model on the first frame that shows at least 4 features consistent with it.
  double lost_timeout = 0.5;
  // After a rough start (initialization = kRough), re-initialise the model and the pose from
  // the midpoint estimate (section II, eq. 3-9) on the first later view whose rays make at
  // least init_min_parallax_deg with the rough start's view. Off: the model EKF alone refines
  // the rough model (the paper's section V.B).
  bool midpoint_after_rough = false;
  // Withholds `converged` while the model updates' innovations are larger than the
  // configured pixel noise explains (nis_monitor.h).
  NisMonitorOptions nis_monitor;
  void Validate() const;
};

// The start's part of the options (EstimatorStart).
StartOptions StartOptionsOf(const EstimatorOptions& options);

}  // namespace pbvs
