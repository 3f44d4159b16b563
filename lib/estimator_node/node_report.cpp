#include "estimator_node/node_report.h"

#include <sstream>

#include "lcm_bridge/bus_names.h"

namespace pbvs {
namespace {}  // namespace

std::string DescribeEstimatorBus(const EstimatorBus& bus) {
  const EstimatorNode& node = bus.node();
  const EstimatorNodeCounters& c = node.counters();
  const EstimatorBusCounters& b = bus.counters();
  const DecoupledEstimator& estimator = node.estimator();
  std::ostringstream line;
  line << "status " << ToString(node.status()) << ", model v" << estimator.model_version();
  if (estimator.initialized()) {
    line << " (" << estimator.model_ekf().num_updates() << " updates"
         << (estimator.model_converged() ? ", converged" : "") << ")";
  }
  line << "; frames " << c.frames_received << " received, " << c.frames_processed << " processed, "
       << c.pose_updates << " updates, " << c.predict_only << " predict-only, " << c.features_gated
       << " features gated (" << c.gate_overrides << " gates overridden); dropped "
       << c.frames_out_of_order << " out of order, " << c.frames_dropped_no_joints
       << " without joints (" << c.frames_before_first_status
       << " before the first ROBOT_STATUS), " << c.frames_dropped_buffer_full
       << " buffer full; waited "
       << c.frames_waited << ", extrapolated " << c.frames_extrapolated << "; ROBOT_STATUS "
       << c.robot_status_received << " (" << c.robot_status_out_of_order << " out of order); "
       << "invalid ROBOT_STATUS " << b.robot_status_invalid << ", IMAGE_FEATURES "
       << b.image_features_invalid << "; unknown labels " << c.unknown_labels << "; inits "
       << c.initialisations << ", re-inits " << c.reinitialisations << ", midpoint switches "
       << c.midpoint_switches << "; model updates " << c.model_updates << " ("
       << c.model_update_skips << " skipped); published pose " << c.poses_published << ", model "
       << c.models_published << ", prediction " << c.predictions_published
       << " (ego-motion fallbacks " << c.ego_prediction_fallbacks << ")"
       << "; skipped non-finite " << c.non_finite_skipped << ", encode failures "
       << b.encode_failures << ", estimator errors " << c.estimator_errors;
  return line.str();
}

}  // namespace pbvs
