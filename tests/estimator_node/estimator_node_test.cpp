#include "estimator_node/estimator_node.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "estimator_node/synthetic_bus_stream.h"
#include "metrics/error_metrics.h"
#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/target_translators.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::StreamEvent;
using test::SyntheticStream;

struct Published {
  int64_t now_utime;
  EstimatorNodeMessage message;
};

// 8 s of the paper_dekf motion: 240 frames, three model updates (N = 60 at 30 Hz).
const SyntheticStream& Stream() {
  static const SyntheticStream stream = [] {
    test::StreamOptions options;
    options.duration_s = 8.0;
    return test::MakeSyntheticStream(test::PaperDekfScenario(), options);
  }();
  return stream;
}

// The same motion with exact pixels and encoders: what is left of a prediction error is the
// prediction's own.
const SyntheticStream& NoiseFreeStream() {
  static const SyntheticStream stream = [] {
    Scenario scenario = test::PaperDekfScenario();
    scenario.pixel_noise_std = 0.0;
    scenario.encoder_resolution = 0.0;
    test::StreamOptions options;
    options.duration_s = 8.0;
    return test::MakeSyntheticStream(scenario, options);
  }();
  return stream;
}

EstimatorOptions GatedEstimatorOptions() {
  EstimatorOptions options = Stream().scenario.estimator;
  options.pose_ekf.gate_chi2 = 13.8;  // chi2(2 dof, 0.999)
  return options;
}

EstimatorNode MakeNode(const EstimatorOptions& estimator = GatedEstimatorOptions(),
                       const EstimatorNodeOptions& options = {}) {
  const Scenario& s = Stream().scenario;
  return EstimatorNode(s.camera, s.robot, s.target, estimator, options);
}

// Feeds the stream (in receive order, ticking the node at each receive time) and collects
// what the node publishes. `edit` may change an event or return false to leave it out.
std::vector<Published> RunStream(EstimatorNode* node,
                                 const std::function<bool(StreamEvent*)>& edit = {},
                                 const SyntheticStream& stream = Stream()) {
  std::vector<Published> published;
  auto collect = [&](std::vector<EstimatorNodeMessage> messages, int64_t now) {
    for (EstimatorNodeMessage& m : messages) published.push_back({now, std::move(m)});
  };
  for (StreamEvent event : stream.events) {
    if (edit && !edit(&event)) continue;
    const int64_t now = event.receive_utime;
    collect(node->OnTick(now), now);
    if (event.kind == StreamEvent::kStatus) {
      collect(node->OnRobotStatus(event.status, now), now);
    } else {
      collect(node->OnFeatures(event.features, now), now);
    }
  }
  collect(node->Flush(stream.events.back().receive_utime), stream.events.back().receive_utime);
  return published;
}

template <typename Message>
std::vector<Message> All(const std::vector<Published>& published) {
  std::vector<Message> out;
  for (const Published& p : published) {
    if (const auto* m = std::get_if<Message>(&p.message)) out.push_back(*m);
  }
  return out;
}

// Frame index by exposure utime, -1 if none.
int FrameIndex(int64_t utime) {
  for (size_t k = 0; k < Stream().frames.size(); ++k) {
    if (Stream().frames[k].utime == utime) return static_cast<int>(k);
  }
  return -1;
}
const test::FrameTruth* TruthAt(int64_t utime) {
  const int k = FrameIndex(utime);
  return k < 0 ? nullptr : &Stream().frames[static_cast<size_t>(k)];
}

double ModelRms(const Eigen::Matrix3Xd& points_O) {
  const Scenario& s = Stream().scenario;
  return RootMeanSquare(ModelCoordinateErrors(s.target.layout(), points_O, s.target.points_O));
}

ImageFeature* FeatureWithLabel(FeatureFrame* frame, int label) {
  for (ImageFeature& feature : frame->features) {
    if (feature.label == label) return &feature;
  }
  return nullptr;
}

TEST(EstimatorNodeTest, ConvergesOnTheBusStreamAndPublishesValidMessages) {
  EstimatorNode node = MakeNode();
  const std::vector<Published> published = RunStream(&node);
  const EstimatorNodeCounters& c = node.counters();
  const int num_frames = static_cast<int>(Stream().frames.size());
  EXPECT_EQ(c.frames_received, num_frames);
  EXPECT_EQ(c.frames_processed, num_frames);
  EXPECT_EQ(c.frames_dropped_no_joints, 0);
  EXPECT_EQ(c.frames_extrapolated, 0);
  EXPECT_EQ(c.frames_out_of_order, 0);
  EXPECT_EQ(c.unknown_labels, 0);
  EXPECT_EQ(c.initialisations, 1);
  EXPECT_EQ(c.reinitialisations, 0);
  EXPECT_EQ(c.pose_updates, num_frames - 1);
  EXPECT_EQ(c.model_updates, 3);
  EXPECT_EQ(c.non_finite_skipped, 0);
  EXPECT_EQ(node.status(), PoseEstimateStatus::kTracking);

  // A TARGET_POSE per frame, stamped with the exposure time and published on receipt.
  const std::vector<PoseEstimate> poses = All<PoseEstimate>(published);
  ASSERT_EQ(static_cast<int>(poses.size()), num_frames);
  for (const Published& p : published) {
    if (const auto* pose = std::get_if<PoseEstimate>(&p.message)) {
      EXPECT_EQ(pose->publish_utime, p.now_utime);
      ASSERT_NE(TruthAt(pose->utime), nullptr);
      EXPECT_EQ(pose->status, PoseEstimateStatus::kTracking);
      // What a subscriber would decode.
      const PoseEstimate decoded = FromLcm(ToLcm(*pose));
      EXPECT_EQ(decoded.utime, pose->utime);
      EXPECT_TRUE(IsFinite(*pose));
    }
  }
  const PoseEstimate& last = poses.back();
  const Pose& X_EO_true = TruthAt(last.utime)->X_EO_true;
  EXPECT_LT(test::TranslationError(last.X_EO, X_EO_true), 0.002);
  EXPECT_LT(test::RotationError(last.X_EO, X_EO_true), 0.02);
  EXPECT_EQ(last.num_features_used, 5);
  EXPECT_GT(last.std[kPoseZ], 0.0);

  // TARGET_MODEL at initialisation and after each of the 3 model updates (plus repeats).
  const std::vector<ModelEstimate> models = All<ModelEstimate>(published);
  ASSERT_GE(models.size(), 4u);
  int version = 0;
  for (const ModelEstimate& model : models) {
    EXPECT_GE(model.model_version, version);
    version = model.model_version;
    EXPECT_EQ(model.labels, Stream().scenario.target.labels);
    EXPECT_EQ(model.origin_label, 5);
    EXPECT_EQ(model.axis_label, 1);
    EXPECT_EQ(model.plane_label, 4);
    EXPECT_NO_THROW(FromLcm(ToLcm(model)));
  }
  EXPECT_EQ(models.front().model_version, 1);
  EXPECT_EQ(models.front().update_count, 0);
  EXPECT_GT(ModelRms(models.front().points_O), 0.005);  // the rough start
  const ModelEstimate& final_model = models.back();
  EXPECT_EQ(final_model.model_version, 4);
  EXPECT_EQ(final_model.update_count, 3);
  EXPECT_LT(ModelRms(final_model.points_O), 0.001);
  EXPECT_GT(final_model.std_O.maxCoeff(), 0.0);
  // The message pose's model version is the latest model's.
  EXPECT_EQ(last.model_version, final_model.model_version);
}

struct PredictionErrors {
  int compared = 0;
  int inside_window = 0;
  double rms_px = 0.0;
  double mean_motion_px = 0.0;  // how far the true pixels moved from the frame before
};

// Each prediction against the true pixels of the frame it is for, after convergence (4 s).
PredictionErrors CompareWithTheNextFrames(const std::vector<FeatureFrame>& predictions,
                                          const SyntheticStream& stream = Stream()) {
  const Scenario& s = stream.scenario;
  PredictionErrors errors;
  double sum_squared = 0.0, sum_motion = 0.0;
  for (const FeatureFrame& prediction : predictions) {
    EXPECT_NO_THROW(FromLcm(ToLcm(prediction)));
    // For the next frame: its exposure time (to within a clock tick) and its seq.
    size_t next = 0;
    for (size_t k = 1; k < stream.frames.size(); ++k) {
      if (std::llabs(stream.frames[k].utime - prediction.utime) <= 1) next = k;
    }
    if (next == 0) continue;  // after the last frame
    const test::FrameTruth& frame = stream.frames[next];
    if (frame.utime < stream.frames.front().utime + 4000000) continue;  // converged at 4 s
    EXPECT_EQ(prediction.features.size(), 5u);
    if (prediction.features.size() != 5u) continue;
    for (size_t j = 0; j < 5; ++j) {
      const ImageFeature& f = prediction.features[j];
      const auto col = static_cast<Eigen::Index>(j);
      EXPECT_EQ(f.label, s.target.labels[j]);
      EXPECT_TRUE(f.found);
      const Vector2 error = f.uv - frame.uv_true.col(col);
      sum_squared += error.squaredNorm();
      sum_motion += (frame.uv_true.col(col) - stream.frames[next - 1].uv_true.col(col)).norm();
      ++errors.compared;
      if (std::abs(error.x()) <= f.window_half_size.x() &&
          std::abs(error.y()) <= f.window_half_size.y()) {
        ++errors.inside_window;
      }
      EXPECT_GE(f.window_half_size.x(), 6.0);
      EXPECT_LE(f.window_half_size.x(), 60.0);
      EXPECT_GT(f.std_px.x(), 0.0);
      EXPECT_LT(f.std_px.x(), 5.0);
    }
  }
  if (errors.compared > 0) {
    errors.rms_px = std::sqrt(sum_squared / errors.compared);
    errors.mean_motion_px = sum_motion / errors.compared;
  }
  return errors;
}

EstimatorOptions EgoMotionOptions() {
  EstimatorOptions options = GatedEstimatorOptions();
  options.pose_ekf.ego_motion = true;
  return options;
}

TEST(EstimatorNodeTest, PredictionsLandOnTheNextFramesTruePixels) {
  EstimatorNode node = MakeNode();
  const std::vector<FeatureFrame> predictions = All<FeatureFrame>(RunStream(&node));
  ASSERT_GT(predictions.size(), 200u);
  const PredictionErrors errors = CompareWithTheNextFrames(predictions);
  ASSERT_GT(errors.compared, 500);
  EXPECT_LT(errors.rms_px, 1.5);
  EXPECT_EQ(errors.inside_window, errors.compared);
  EXPECT_EQ(node.counters().ego_prediction_fallbacks, 0);  // not asked for
}

// With ego_motion the filter's rates hold only the residual: the prediction must carry the
// arm's own motion, from the encoders, to land as well as the constant-velocity one.
TEST(EstimatorNodeTest, EgoMotionPredictionsLandOnTheNextFramesTruePixels) {
  EstimatorNode node = MakeNode(EgoMotionOptions());
  const std::vector<FeatureFrame> predictions = All<FeatureFrame>(RunStream(&node));
  ASSERT_GT(predictions.size(), 200u);
  const PredictionErrors errors = CompareWithTheNextFrames(predictions);
  ASSERT_GT(errors.compared, 500);
  EXPECT_LT(errors.rms_px, 1.5);
  EXPECT_LT(errors.rms_px, 0.5 * errors.mean_motion_px);  // it did predict the motion
  EXPECT_EQ(errors.inside_window, errors.compared);
  // At most the first frame's: the stream's first ROBOT_STATUS samples are 10 ms apart.
  EXPECT_LE(node.counters().ego_prediction_fallbacks, 1);
  EXPECT_EQ(node.counters().non_finite_skipped, 0);
}

// Noise-free, for both settings: the constant-velocity prediction misses by the pose's
// acceleration over a frame, the ego-motion one by the joints' third derivative.
TEST(EstimatorNodeTest, NoiseFreePredictionsLandOnTheNextFramesTruePixels) {
  PredictionErrors errors[2];
  for (const bool ego_motion : {false, true}) {
    EstimatorOptions estimator = GatedEstimatorOptions();
    estimator.pose_ekf.ego_motion = ego_motion;
    EstimatorNode node = MakeNode(estimator);
    const std::vector<FeatureFrame> predictions =
        All<FeatureFrame>(RunStream(&node, {}, NoiseFreeStream()));
    ASSERT_GT(predictions.size(), 200u);
    PredictionErrors& e = errors[ego_motion ? 1 : 0];
    e = CompareWithTheNextFrames(predictions, NoiseFreeStream());
    ASSERT_GT(e.compared, 500);
    EXPECT_EQ(e.inside_window, e.compared);
    EXPECT_LE(node.counters().ego_prediction_fallbacks, ego_motion ? 1 : 0);
  }
  EXPECT_LT(errors[0].rms_px, 0.5);   // measured 0.29 px
  EXPECT_LT(errors[1].rms_px, 0.05);  // measured 0.009 px
  EXPECT_LT(errors[1].rms_px, 0.1 * errors[0].rms_px);
}

// A joint-velocity window holding fewer than 3 ROBOT_STATUS samples (15 ms at 100 Hz): every
// prediction falls back to constant velocity, counted, finite and in the image.
TEST(EstimatorNodeTest, EgoMotionPredictionWithTooFewJointSamplesFallsBackToConstantVelocity) {
  EstimatorNodeOptions options;
  options.joint_velocity_window_s = 0.015;
  EstimatorNode node = MakeNode(EgoMotionOptions(), options);
  const std::vector<FeatureFrame> predictions = All<FeatureFrame>(RunStream(&node));
  ASSERT_GT(predictions.size(), 200u);
  EXPECT_EQ(node.counters().ego_prediction_fallbacks, node.counters().predictions_published);
  EXPECT_EQ(node.counters().non_finite_skipped, 0);
  EXPECT_EQ(node.counters().estimator_errors, 0);
  for (const FeatureFrame& prediction : predictions) {
    EXPECT_TRUE(IsFinite(prediction));
    for (const ImageFeature& f : prediction.features) EXPECT_TRUE(f.found);
  }
  // The constant-velocity prediction of the last frame's filter, which with ego_motion holds
  // only the residual rates (so it misses by about a frame's motion, 7 px here).
  const FeaturePrediction cv = PredictFeatures(
      node.estimator().pose_ekf(), node.frame_period_s(), node.estimator().points_O(), {},
      node.layout().labels(), std::vector<double>(5, 0.0), node.options().prediction);
  for (size_t j = 0; j < 5; ++j) {
    EXPECT_LT((predictions.back().features[j].uv - cv.features[j].uv).norm(), 1e-9);
  }
}

TEST(EstimatorNodeTest, GatingRejectsAnInjectedOutlier) {
  const int label = 3;
  const int outlier_frame = 150;  // 5 s in: converged
  EstimatorNode clean = MakeNode();
  RunStream(&clean);
  EstimatorNode node = MakeNode();
  const std::vector<Published> published = RunStream(&node, [&](StreamEvent* event) {
    if (event->frame_index == outlier_frame) {
      FeatureWithLabel(&event->features, label)->uv += Vector2(40.0, 0.0);
    }
    return true;
  });
  EXPECT_GE(node.counters().features_gated, clean.counters().features_gated + 1);
  for (const PoseEstimate& pose : All<PoseEstimate>(published)) {
    if (pose.utime != Stream().frames[outlier_frame].utime) continue;
    EXPECT_EQ(pose.num_features_used, 4);
    const Pose& truth = TruthAt(pose.utime)->X_EO_true;
    EXPECT_LT(test::TranslationError(pose.X_EO, truth), 0.002);
  }
  // Without the gate the same outlier pulls the pose.
  EstimatorOptions ungated = GatedEstimatorOptions();
  ungated.pose_ekf.gate_chi2 = 0.0;
  EstimatorNode open = MakeNode(ungated);
  const std::vector<Published> open_published = RunStream(&open, [&](StreamEvent* event) {
    if (event->frame_index == outlier_frame) {
      FeatureWithLabel(&event->features, label)->uv += Vector2(40.0, 0.0);
    }
    return true;
  });
  EXPECT_EQ(open.counters().features_gated, 0);
  for (const PoseEstimate& pose : All<PoseEstimate>(open_published)) {
    if (pose.utime == Stream().frames[outlier_frame].utime) {
      EXPECT_EQ(pose.num_features_used, 5);
    }
  }
}

TEST(EstimatorNodeTest, FewerThanThreeFeaturesPredictsOnlyThenLostThenTracksAgain) {
  // Frames 120..149 (1 s) keep two features: predict only, LOST after lost_timeout (0.5 s).
  EstimatorNode node = MakeNode();
  const std::vector<Published> published = RunStream(&node, [&](StreamEvent* event) {
    if (event->frame_index >= 120 && event->frame_index < 150) {
      for (ImageFeature& f : event->features.features) f.found = f.label == 1 || f.label == 5;
    }
    return true;
  });
  EXPECT_EQ(node.counters().predict_only, 30);
  EXPECT_EQ(node.counters().reinitialisations, 0);  // 1 s < reinit_after_lost_s
  int lost = 0;
  for (const PoseEstimate& pose : All<PoseEstimate>(published)) {
    const int k = FrameIndex(pose.utime);
    if (k >= 120 && k < 150) {
      EXPECT_EQ(pose.num_features_used, 0) << "frame " << k;
      if (pose.status == PoseEstimateStatus::kLost) ++lost;
      EXPECT_NE(pose.status, PoseEstimateStatus::kInitialising);
    } else if (k >= 150) {
      EXPECT_EQ(pose.status, PoseEstimateStatus::kTracking) << "frame " << k;
    }
  }
  EXPECT_GT(lost, 10);
  EXPECT_LT(lost, 20);
  // No predictions while LOST.
  for (const Published& p : published) {
    if (const auto* prediction = std::get_if<FeatureFrame>(&p.message)) {
      const int k = static_cast<int>(prediction->image_seq);
      EXPECT_FALSE(k > 137 && k <= 150) << "prediction for frame " << k << " while LOST";
    }
  }
  EXPECT_EQ(node.status(), PoseEstimateStatus::kTracking);
}

TEST(EstimatorNodeTest, KeepsTheModelThroughALongLossAndReacquiresThePoseWithIt) {
  EstimatorNodeOptions options;
  options.reinit_after_lost_s = 1.5;
  EstimatorNode node = MakeNode(GatedEstimatorOptions(), options);
  const int64_t loss_start = Stream().frames[130].utime;
  const int64_t loss_end = Stream().frames[190].utime;
  const std::vector<Published> published = RunStream(&node, [&](StreamEvent* event) {
    // 2 s (frames 130..189) with no features, their positions NaN (a tracker may send that).
    if (event->frame_index >= 130 && event->frame_index < 190) {
      for (ImageFeature& f : event->features.features) {
        f.found = false;
        f.uv = Vector2(std::nan(""), std::nan(""));
      }
    }
    return true;
  });
  const EstimatorNodeCounters& c = node.counters();
  EXPECT_EQ(c.reinitialisations, 0);
  EXPECT_EQ(c.initialisations, 1);
  EXPECT_EQ(c.reacquisitions, 1);
  EXPECT_EQ(node.status(), PoseEstimateStatus::kTracking);
  // Every frame of the loss is published; LOST from lost_timeout (0.5 s) on, never
  // INITIALISING, and TRACKING again on the first frame back.
  const int64_t lost_timeout = static_cast<int64_t>(GatedEstimatorOptions().lost_timeout * 1e6);
  int lost = 0, during = 0;
  for (const PoseEstimate& pose : All<PoseEstimate>(published)) {
    if (pose.utime < loss_start || pose.utime > loss_end) continue;
    EXPECT_NE(pose.status, PoseEstimateStatus::kInitialising);
    if (pose.utime == loss_end) {
      EXPECT_EQ(pose.status, PoseEstimateStatus::kTracking);
    }
    if (pose.utime < loss_end) ++during;
    if (pose.status == PoseEstimateStatus::kLost) {
      ++lost;
      EXPECT_GT(pose.utime - loss_start, lost_timeout - 40000);
    } else if (pose.utime - loss_start > lost_timeout + 40000 && pose.utime < loss_end) {
      ADD_FAILURE() << "not LOST at " << 1e-6 * static_cast<double>(pose.utime - loss_start) << " s";
    }
  }
  EXPECT_EQ(during, 60);
  EXPECT_GT(lost, 40);
  // The model is the one learnt before the loss (no new start), and the pose is found again.
  const std::vector<ModelEstimate> models = All<ModelEstimate>(published);
  double before = -1.0, after = -1.0;
  for (const ModelEstimate& model : models) {
    if (model.utime < loss_start) before = ModelRms(model.points_O);
    after = ModelRms(model.points_O);
  }
  ASSERT_GT(before, 0.0);
  EXPECT_LE(after, 1.2 * before) << "model RMS before the loss " << before << " m, after " << after;
  const PoseEstimate last = All<PoseEstimate>(published).back();
  EXPECT_LT(test::TranslationError(last.X_EO, TruthAt(last.utime)->X_EO_true), 0.002);
}

TEST(EstimatorNodeTest, RestartsWhenTheFeaturesAfterALongLossDoNotFitTheKeptModel) {
  EstimatorNodeOptions options;
  options.reinit_after_lost_s = 1.5;
  EstimatorNode node = MakeNode(GatedEstimatorOptions(), options);
  const std::vector<Published> published = RunStream(&node, [&](StreamEvent* event) {
    if (event->frame_index >= 130 && event->frame_index < 190) {
      for (ImageFeature& f : event->features.features) f.found = false;
    }
    // Back with two labels swapped for a few frames: no pose of the kept model explains them.
    if (event->frame_index >= 190 && event->frame_index < 195) {
      std::swap(event->features.features[0].uv, event->features.features[1].uv);
    }
    return true;
  });
  const EstimatorNodeCounters& c = node.counters();
  EXPECT_EQ(c.reacquisitions, 0);
  EXPECT_EQ(c.reinitialisations, 1);
  EXPECT_EQ(c.initialisations, 2);
}

TEST(EstimatorNodeTest, FramesWaitForCoveringJointsAndAreDroppedWithoutThem) {
  EstimatorNode node = MakeNode();
  const int64_t t0 = Stream().frames.front().utime;
  JointVector q = Stream().scenario.robot.home_position;
  auto status_at = [&](int64_t utime) {
    RobotStatus status;
    status.joints.utime = utime;
    status.joints.position = q;
    status.joints.velocity = JointVector::Zero(q.size());
    status.commanded_position = q;
    return status;
  };
  FeatureFrame frame;  // the features of some frame
  for (const StreamEvent& e : Stream().events) {
    if (e.kind == StreamEvent::kFeatures) frame = e.features;
  }
  node.OnRobotStatus(status_at(t0 - 10000), t0);
  // The exposure is after the newest encoder read: wait.
  frame.utime = t0;
  EXPECT_TRUE(node.OnFeatures(frame, t0 + 1000).empty());
  EXPECT_EQ(node.num_waiting_frames(), 1);
  EXPECT_TRUE(node.OnTick(t0 + 40000).empty());  // before max_wait_s (50 ms)
  // A covering ROBOT_STATUS releases it: one TARGET_POSE (INITIALISING or initialised).
  std::vector<EstimatorNodeMessage> out = node.OnRobotStatus(status_at(t0 + 5000), t0 + 45000);
  EXPECT_EQ(node.num_waiting_frames(), 0);
  EXPECT_EQ(node.counters().frames_processed, 1);
  EXPECT_EQ(node.counters().frames_waited, 1);
  ASSERT_FALSE(out.empty());
  // Not covered within max_wait_s but within max_extrapolation_s (20 ms) of the newest read.
  frame.utime = t0 + 20000;
  EXPECT_TRUE(node.OnFeatures(frame, t0 + 50000).empty());
  EXPECT_FALSE(node.OnTick(t0 + 100000).empty());
  EXPECT_EQ(node.counters().frames_extrapolated, 1);
  // Too far beyond the newest read: dropped after the wait.
  frame.utime = t0 + 200000;
  node.OnFeatures(frame, t0 + 210000);
  EXPECT_TRUE(node.OnTick(t0 + 300000).empty());
  EXPECT_EQ(node.counters().frames_dropped_no_joints, 1);
  // Older than the previous frame: dropped at once.
  frame.utime = t0 + 100000;
  EXPECT_TRUE(node.OnFeatures(frame, t0 + 310000).empty());
  EXPECT_EQ(node.counters().frames_out_of_order, 1);
  EXPECT_EQ(node.num_waiting_frames(), 0);
  // Older than the joint history: dropped at once.
  EstimatorNodeOptions short_history;
  short_history.joint_history.span_s = 0.05;
  EstimatorNode short_node = MakeNode(GatedEstimatorOptions(), short_history);
  for (int k = 0; k < 20; ++k) short_node.OnRobotStatus(status_at(t0 + 10000 * k), t0);
  frame.utime = t0 + 1000;
  short_node.OnFeatures(frame, t0 + 200000);
  EXPECT_EQ(short_node.counters().frames_dropped_no_joints, 1);
  EXPECT_EQ(short_node.num_waiting_frames(), 0);
  // Neither was exposed before the first ROBOT_STATUS: both are real drops.
  EXPECT_EQ(node.counters().frames_before_first_status, 0);
  EXPECT_EQ(short_node.counters().frames_before_first_status, 0);
  // The start-up race: an image exposed 2.5 ms before the first ROBOT_STATUS the node ever
  // receives is dropped as older than the joint history, and counted as such.
  EstimatorNode racing = MakeNode();
  frame.utime = t0 + 1000;
  racing.OnFeatures(frame, t0 + 1000);
  racing.OnRobotStatus(status_at(frame.utime + 2500), t0 + 4000);
  EXPECT_EQ(racing.counters().frames_dropped_no_joints, 1);
  EXPECT_EQ(racing.counters().frames_before_first_status, 1);
}

TEST(EstimatorNodeTest, BadInputIsCountedAndNeverPublishesNaN) {
  EstimatorNode node = MakeNode();
  std::vector<Published> published = RunStream(&node, [&](StreamEvent* event) {
    if (event->kind == StreamEvent::kStatus && event->status.joints.utime % 7 == 0) {
      event->status.joints.position.conservativeResize(3);  // wrong joint count
    }
    if (event->frame_index == 100) {
      FeatureWithLabel(&event->features, 2)->uv.x() = std::numeric_limits<double>::quiet_NaN();
    }
    if (event->frame_index == 101) {
      event->features.features.push_back(ImageFeature{42, Vector2(1.0, 2.0), true});
    }
    if (event->frame_index == 160) {
      event->features.utime = Stream().frames[159].utime;  // repeated utime: out of order
    }
    return true;
  });
  const EstimatorNodeCounters& c = node.counters();
  EXPECT_GT(c.robot_status_rejected, 0);
  EXPECT_EQ(c.unknown_labels, 1);
  EXPECT_EQ(c.frames_out_of_order, 1);
  for (const Published& p : published) {
    EXPECT_TRUE(std::visit([](const auto& m) { return IsFinite(m); }, p.message));
  }
  EXPECT_EQ(node.status(), PoseEstimateStatus::kTracking);

  // Absurd encoders (finite, so they pass the translators) put X_BE anywhere and wreck the
  // model EKF's triangulation: whatever the estimator makes of it, nothing non-finite is
  // published.
  EstimatorNode wild = MakeNode();
  published = RunStream(&wild, [&](StreamEvent* event) {
    if (event->kind == StreamEvent::kStatus &&
        event->status.joints.utime > Stream().frames[100].utime) {
      event->status.joints.position.setConstant(1e300);
    }
    return true;
  });
  EXPECT_GT(wild.counters().frames_processed, 200);
  for (const Published& p : published) {
    EXPECT_TRUE(std::visit([](const auto& m) { return IsFinite(m); }, p.message));
  }
}

TEST(EstimatorNodeTest, MessageFiniteChecks) {
  PoseEstimate pose;
  EXPECT_TRUE(IsFinite(pose));
  pose.std[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(IsFinite(pose));
  ModelEstimate model;
  model.points_O = Eigen::Matrix3Xd::Zero(3, 2);
  model.std_O = Eigen::Matrix3Xd::Zero(3, 2);
  EXPECT_TRUE(IsFinite(model));
  model.std_O(1, 1) = std::nan("");
  EXPECT_FALSE(IsFinite(model));
  FeatureFrame frame;
  frame.features.resize(2);
  EXPECT_TRUE(IsFinite(frame));
  frame.features[1].window_half_size.x() = std::nan("");
  EXPECT_FALSE(IsFinite(frame));
  EXPECT_STREQ(ChannelOf(EstimatorNodeMessage(pose)), "TARGET_POSE");
  EXPECT_STREQ(ChannelOf(EstimatorNodeMessage(model)), "TARGET_MODEL");
  EXPECT_STREQ(ChannelOf(EstimatorNodeMessage(frame)), "FEATURE_PREDICTION");
}

TEST(EstimatorNodeTest, InvalidOptionsThrow) {
  EstimatorNodeOptions options;
  options.max_wait_s = -1.0;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { MakeNode(GatedEstimatorOptions(), options); }, {"max_wait_s", "received -1"});
  options = {};
  options.prediction.max_half_size_px = 1.0;
  EXPECT_THROW(MakeNode(GatedEstimatorOptions(), options), std::invalid_argument);
  options = {};
  options.max_buffered_frames = 0;
  EXPECT_THROW(MakeNode(GatedEstimatorOptions(), options), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
