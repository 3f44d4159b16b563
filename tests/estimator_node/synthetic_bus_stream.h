#pragma once
// A synthetic bus recording for the estimator node tests: the paper_dekf scenario's ellipse
// motion (config/scenarios/paper_dekf.yaml) as ROBOT_STATUS at 100 Hz (quantised encoders) and
// IMAGE_FEATURES at 30 Hz (ViewSimulator's noisy pixels, features in shuffled label order),
// with receive times a little after the measurement times, in receive order. Camera frames
// fall between encoder reads, so the node must interpolate.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "experiment/scenario.h"
#include "experiment/scenario_lookup.h"
#include "experiment/view_simulator.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {
namespace test {

struct StreamOptions {
  double duration_s = 12.0;
  double status_rate_hz = 100.0;
  double camera_rate_hz = 30.0;
  int64_t start_utime = 1700000000000000;  // us, a wall-clock-like epoch
  int64_t camera_offset_us = 3300;         // first exposure after the first encoder read
  int64_t status_latency_us = 1000;        // receive time - encoder read time
  int64_t features_latency_us = 15000;     // receive time - exposure time
  uint64_t seed = 7;
};

struct StreamEvent {
  enum Kind { kStatus, kFeatures } kind = kStatus;
  int64_t receive_utime = 0;  // the bus (or log) time it arrives
  RobotStatus status;         // kStatus
  FeatureFrame features;      // kFeatures
  int frame_index = -1;       // kFeatures: index into SyntheticStream::frames
};

struct FrameTruth {
  int64_t utime = 0;         // exposure
  Eigen::Matrix2Xd uv_true;  // exact pixels, layout order
  Pose X_EO_true;
};

struct SyntheticStream {
  Scenario scenario;
  std::vector<StreamEvent> events;  // receive order
  std::vector<FrameTruth> frames;
};

inline Scenario PaperDekfScenario() { return LoadScenario(FindScenarioFile("paper_dekf")); }

inline SyntheticStream MakeSyntheticStream(const Scenario& scenario,
                                           const StreamOptions& options = {}) {
  SyntheticStream stream;
  stream.scenario = scenario;
  const ViewSimulator simulator(scenario);
  std::mt19937_64 rng(options.seed);
  JointVector seed = scenario.robot.home_position;
  auto q_at = [&](double t) {
    seed = simulator.SolveView(scenario.motion.ViewAt(t), seed);
    return seed;
  };
  // Encoder reads.
  const int num_status = static_cast<int>(std::floor(options.duration_s * options.status_rate_hz));
  for (int k = 0; k <= num_status; ++k) {
    const double t = k / options.status_rate_hz;
    const JointVector q_true = q_at(t);
    JointVector q = q_true;
    if (scenario.encoder_resolution > 0.0) {
      for (int i = 0; i < q.size(); ++i) {
        q[i] = std::round(q[i] / scenario.encoder_resolution) * scenario.encoder_resolution;
      }
    }
    StreamEvent event;
    event.kind = StreamEvent::kStatus;
    event.status.joints.utime = options.start_utime + std::llround(t * 1e6);
    event.status.joints.position = q;
    event.status.joints.velocity = JointVector::Zero(q.size());
    event.status.commanded_position = q;
    event.status.mode = RobotMode::kTracking;
    event.receive_utime = event.status.joints.utime + options.status_latency_us;
    stream.events.push_back(event);
  }
  // Camera frames.
  seed = scenario.robot.home_position;
  const std::vector<int>& labels = simulator.layout().labels();
  for (int i = 0;; ++i) {
    const int64_t offset_us =
        options.camera_offset_us + std::llround(i * 1e6 / options.camera_rate_hz);
    if (offset_us > std::llround(options.duration_s * 1e6)) break;
    const double t = 1e-6 * static_cast<double>(offset_us);
    const int64_t utime = options.start_utime + offset_us;
    const SimulatedFrame frame = simulator.Simulate(utime, q_at(t), &rng);
    FrameTruth truth;
    truth.utime = utime;
    truth.uv_true = frame.uv_true;
    truth.X_EO_true = frame.X_EO_true;
    StreamEvent event;
    event.kind = StreamEvent::kFeatures;
    event.features.utime = utime;
    event.features.image_seq = i;
    event.features.publish_utime = utime + options.features_latency_us;
    std::vector<int> order(labels.size());
    for (size_t j = 0; j < order.size(); ++j) order[j] = static_cast<int>(j);
    std::shuffle(order.begin(), order.end(), rng);  // the node must not rely on the order
    for (const int j : order) {
      ImageFeature feature;
      feature.label = labels[j];
      feature.found = frame.view.found[j];
      feature.uv = feature.found ? Vector2(frame.view.uv_px.col(j)) : Vector2::Zero();
      event.features.features.push_back(feature);
    }
    event.receive_utime = utime + options.features_latency_us;
    event.frame_index = static_cast<int>(stream.frames.size());
    stream.frames.push_back(truth);
    stream.events.push_back(event);
  }
  std::stable_sort(
      stream.events.begin(), stream.events.end(),
      [](const StreamEvent& a, const StreamEvent& b) { return a.receive_utime < b.receive_utime; });
  return stream;
}

}  // namespace test
}  // namespace pbvs
