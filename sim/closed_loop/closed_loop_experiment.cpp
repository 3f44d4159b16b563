#include "sim/closed_loop/closed_loop_experiment.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "metrics/json_format.h"
#include "geometry/roll_pitch_yaw.h"
#include "lcm_bridge/bus_names.h"

namespace pbvs {
namespace {

constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / M_PI;

std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// "median / p95 / max" of a sample, or "n/a".
std::string Spread(const SampleStatistics& s, int digits) {
  if (s.count == 0) return "n/a";
  return Fixed(s.median, digits) + " / " + Fixed(s.p95, digits) + " / " + Fixed(s.max, digits);
}

std::string Percent(int part, int whole) {
  if (whole == 0) return "n/a";
  return Fixed(100.0 * part / whole, 1) + " %";
}

std::string JsonStatistics(const SampleStatistics& s) {
  return "{\"count\": " + std::to_string(s.count) + ", \"mean\": " + Json(s.mean) +
         ", \"median\": " + Json(s.median) + ", \"p95\": " + Json(s.p95) +
         ", \"max\": " + Json(s.max) + "}";
}

// A positive time, else NaN (the trial's -1 for "never").
double TimeOrNan(double t) { return t >= 0.0 ? t : std::nan(""); }

}  // namespace

ClosedLoopSummary Summarise(const std::vector<ClosedLoopTrial>& trials) {
  ClosedLoopSummary s;
  s.trials = static_cast<int>(trials.size());
  std::vector<double> converged_time, servo_time, translation, rotation, holds, rmse_servo,
      rmse_final, lost, wall, released, told_ec, final_ec_mm, final_ec_deg, refined_time;
  for (const ClosedLoopTrial& t : trials) {
    if (t.goal_reachable) {
      ++s.reachable;
      if (t.released_rotation > 0.0) {
        ++s.released;
        released.push_back(kDeg * t.released_rotation);
      }
      if (t.converged) {
        ++s.reachable_converged;
        converged_time.push_back(t.time_to_converged);
      }
    } else {
      ++s.unreachable;
      if (t.converged) ++s.unreachable_converged;
      if (!t.converged && t.final_reason == ToString(ServoReason::kGoalUnreachable)) {
        ++s.unreachable_refused;
      }
    }
    if (!t.converged && t.final_reason == ToString(ServoReason::kNone)) ++s.silent;
    if (t.converged) {
      translation.push_back(kMm * t.final_translation_error);
      rotation.push_back(kDeg * t.final_rotation_error);
    }
    told_ec.push_back(kMm * t.told_X_EC_translation_error);
    final_ec_mm.push_back(kMm * t.final_X_EC_translation_error);
    final_ec_deg.push_back(kDeg * t.final_X_EC_rotation_error);
    if (t.time_hand_eye_refined >= 0.0) {
      ++s.hand_eye_refined;
      refined_time.push_back(t.time_hand_eye_refined);
    }
    servo_time.push_back(TimeOrNan(t.time_to_servo));
    holds.push_back(t.holds);
    rmse_servo.push_back(t.model_rmse_at_servo >= 0.0 ? kMm * t.model_rmse_at_servo : std::nan(""));
    rmse_final.push_back(t.final_model_rmse >= 0.0 ? kMm * t.final_model_rmse : std::nan(""));
    lost.push_back(100.0 * t.features_lost_fraction);
    wall.push_back(t.wall_seconds);
  }
  s.time_to_converged = Summarize(converged_time);
  s.time_to_servo = Summarize(servo_time);
  s.final_translation_mm = Summarize(translation);
  s.final_rotation_deg = Summarize(rotation);
  s.holds = Summarize(holds);
  s.model_rmse_at_servo_mm = Summarize(rmse_servo);
  s.final_model_rmse_mm = Summarize(rmse_final);
  s.features_lost_percent = Summarize(lost);
  s.wall_seconds = Summarize(wall);
  s.released_rotation_deg = Summarize(released);
  s.told_X_EC_mm = Summarize(told_ec);
  s.final_X_EC_mm = Summarize(final_ec_mm);
  s.final_X_EC_deg = Summarize(final_ec_deg);
  s.time_hand_eye_refined = Summarize(refined_time);
  return s;
}

ClosedLoopResults RunClosedLoopExperiment(
    const ClosedLoopScenario& scenario,
    const std::function<void(int, int, const ClosedLoopTrial&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  ClosedLoopResults results;
  results.scenario = scenario.name;
  results.file = scenario.file;
  results.description = scenario.description;
  results.pixel_noise_std = scenario.setup.feature_camera.pixel_noise_std;
  results.duration = scenario.setup.duration;
  for (int i = 0; i < scenario.trials; ++i) {
    results.trials.push_back(RunClosedLoop(TrialSetup(scenario, i)));
    if (progress) progress(i + 1, scenario.trials, results.trials.back());
  }
  results.summary = Summarise(results.trials);
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

void WriteClosedLoopMarkdown(const ClosedLoopResults& r, std::ostream& out) {
  const ClosedLoopSummary& s = r.summary;
  out << "## " << r.scenario << "\n\n";
  if (!r.description.empty()) out << r.description << "\n\n";
  out << s.trials << " closed-loop runs in process (" << r.file << "), " << Fixed(r.duration, 0)
      << " s each, pixel noise " << r.pixel_noise_std << " px; "
      << Fixed(r.wall_seconds, 1) << " s wall.\n\n"
      << "| figure | value |\n|---|---|\n"
      << "| goal reachable (true target) | " << s.reachable << " of " << s.trials << " |\n"
      << "| reachable runs that reached CONVERGED | " << s.reachable_converged << " ("
      << Percent(s.reachable_converged, s.reachable) << ") |\n"
      << "| unreachable runs refused with REASON_GOAL_UNREACHABLE | " << s.unreachable_refused
      << " of " << s.unreachable << " |\n"
      << "| unreachable runs that converged anyway | " << s.unreachable_converged << " |\n"
      << "| reachable goals that release a rotation (the arm lacks it; not in the errors) | "
      << s.released << ", released deg " << Spread(s.released_rotation_deg, 2) << " |\n"
      << "| runs not converged with no reason on PBVS_STATUS | " << s.silent << " |\n"
      << "| time to CONVERGED, s (median / p95 / max) | " << Spread(s.time_to_converged, 2)
      << " |\n"
      << "| time to SERVO, s | " << Spread(s.time_to_servo, 2) << " |\n"
      << "| true final error, mm (converged runs) | " << Spread(s.final_translation_mm, 3)
      << " |\n"
      << "| true final error, deg | " << Spread(s.final_rotation_deg, 3) << " |\n"
      << "| X_EC error told, mm | " << Spread(s.told_X_EC_mm, 2) << " |\n"
      << "| runs whose X_EC was refined from the target | " << s.hand_eye_refined << " of "
      << s.trials << ", at s " << Spread(s.time_hand_eye_refined, 2) << " |\n"
      << "| X_EC error at the end, mm | " << Spread(s.final_X_EC_mm, 3) << " |\n"
      << "| X_EC error at the end, deg | " << Spread(s.final_X_EC_deg, 4) << " |\n"
      << "| model RMSE when SERVO began, mm | " << Spread(s.model_rmse_at_servo_mm, 3) << " |\n"
      << "| final model RMSE, mm | " << Spread(s.final_model_rmse_mm, 3) << " |\n"
      << "| HOLDs per run | " << Spread(s.holds, 0) << " |\n"
      << "| features out of view, % of observations | " << Spread(s.features_lost_percent, 1)
      << " |\n\n";
  bool header = false;
  for (const ClosedLoopTrial& t : r.trials) {
    const bool notable = (t.goal_reachable && !t.converged) || (!t.goal_reachable);
    if (!notable) continue;
    if (!header) {
      out << "| seed | p | X_BO x, y (m), yaw (deg) | goal reachable | end mode | reason | "
             "PBVS_STATUS message at the end |\n|---|---|---|---|---|---|---|\n";
      header = true;
    }
    const Vector3 rpy = RpyFromRotation(t.X_BO.linear());
    std::string message = t.final_message;
    for (char& c : message) {
      if (c == '|') c = '/';
    }
    out << "| " << t.seed << " | " << t.num_features << " | " << Fixed(t.X_BO.translation().x(), 3)
        << ", " << Fixed(t.X_BO.translation().y(), 3) << ", " << Fixed(kDeg * rpy[0], 1) << " | "
        << (t.goal_reachable ? "yes" : "no") << " | " << ToString(t.final_mode) << " | "
        << t.final_reason << " | " << message << " |\n";
  }
  if (header) out << "\n";
}

void WriteClosedLoopJson(const ClosedLoopResults& r, std::ostream& out) {
  const ClosedLoopSummary& s = r.summary;
  out << "{\n  \"scenario\": " << JsonString(r.scenario) << ",\n  \"file\": " << JsonString(r.file)
      << ",\n  \"pixel_noise_std_px\": " << Json(r.pixel_noise_std)
      << ",\n  \"duration_s\": " << Json(r.duration) << ",\n  \"wall_seconds\": "
      << Json(r.wall_seconds) << ",\n  \"summary\": {\"trials\": " << s.trials
      << ", \"reachable\": " << s.reachable << ", \"reachable_converged\": "
      << s.reachable_converged << ", \"unreachable\": " << s.unreachable
      << ", \"unreachable_refused\": " << s.unreachable_refused
      << ", \"unreachable_converged\": " << s.unreachable_converged
      << ", \"silent\": " << s.silent << ", \"released\": " << s.released
      << ",\n    \"released_rotation_deg\": " << JsonStatistics(s.released_rotation_deg)
      << ", \"hand_eye_refined\": " << s.hand_eye_refined
      << ",\n    \"X_EC_told_error_mm\": " << JsonStatistics(s.told_X_EC_mm)
      << ",\n    \"X_EC_final_error_mm\": " << JsonStatistics(s.final_X_EC_mm)
      << ",\n    \"X_EC_final_error_deg\": " << JsonStatistics(s.final_X_EC_deg)
      << ",\n    \"time_hand_eye_refined_s\": " << JsonStatistics(s.time_hand_eye_refined)
      << ",\n    \"time_to_converged_s\": " << JsonStatistics(s.time_to_converged)
      << ",\n    \"time_to_servo_s\": " << JsonStatistics(s.time_to_servo)
      << ",\n    \"final_translation_error_mm\": " << JsonStatistics(s.final_translation_mm)
      << ",\n    \"final_rotation_error_deg\": " << JsonStatistics(s.final_rotation_deg)
      << ",\n    \"model_rmse_at_servo_mm\": " << JsonStatistics(s.model_rmse_at_servo_mm)
      << ",\n    \"final_model_rmse_mm\": " << JsonStatistics(s.final_model_rmse_mm)
      << ",\n    \"holds\": " << JsonStatistics(s.holds)
      << ",\n    \"features_lost_percent\": " << JsonStatistics(s.features_lost_percent)
      << "},\n  \"runs\": [";
  for (size_t i = 0; i < r.trials.size(); ++i) {
    const ClosedLoopTrial& t = r.trials[i];
    const Vector3 rpy = RpyFromRotation(t.X_BO.linear());
    out << (i ? "," : "") << "\n    {\"seed\": " << t.seed << ", \"num_features\": "
        << t.num_features << ", \"X_BO\": {\"translation\": [" << Json(t.X_BO.translation().x())
        << ", " << Json(t.X_BO.translation().y()) << ", " << Json(t.X_BO.translation().z())
        << "], \"rpy_deg\": [" << Json(kDeg * rpy[0]) << ", " << Json(kDeg * rpy[1]) << ", "
        << Json(kDeg * rpy[2]) << "]}, \"goal_reachable\": "
        << (t.goal_reachable ? "true" : "false") << ", \"goal_check\": "
        << JsonString(t.goal_check)
        << ", \"released_rotation_deg\": " << Json(kDeg * t.released_rotation)
        << ", \"converged\": " << (t.converged ? "true" : "false")
        << ", \"time_to_converged_s\": " << Json(TimeOrNan(t.time_to_converged))
        << ", \"time_to_servo_s\": " << Json(TimeOrNan(t.time_to_servo))
        << ", \"time_model_converged_s\": " << Json(TimeOrNan(t.time_model_converged))
        << ", \"final_translation_error_mm\": " << Json(kMm * t.final_translation_error)
        << ", \"final_rotation_error_deg\": " << Json(kDeg * t.final_rotation_error)
        << ", \"final_estimated_translation_error_mm\": "
        << Json(kMm * t.final_estimated_translation_error)
        << ", \"final_pose_error_mm\": " << Json(kMm * t.final_pose_translation_error)
        << ", \"final_pose_error_deg\": " << Json(kDeg * t.final_pose_rotation_error)
        << ", \"X_EC_told_error_mm\": " << Json(kMm * t.told_X_EC_translation_error)
        << ", \"X_EC_told_error_deg\": " << Json(kDeg * t.told_X_EC_rotation_error)
        << ", \"X_EC_final_error_mm\": " << Json(kMm * t.final_X_EC_translation_error)
        << ", \"X_EC_final_error_deg\": " << Json(kDeg * t.final_X_EC_rotation_error)
        << ", \"time_hand_eye_refined_s\": " << Json(TimeOrNan(t.time_hand_eye_refined))
        << ", \"hand_eye_state\": " << JsonString(t.hand_eye_state)
        << ", \"hand_eye_message\": " << JsonString(t.hand_eye_message)
        << ", \"final_mode\": " << JsonString(ToString(t.final_mode))
        << ", \"final_reason\": " << JsonString(t.final_reason)
        << ", \"final_message\": " << JsonString(t.final_message) << ", \"holds\": " << t.holds
        << ", \"model_updates\": " << t.estimator_counters.model_updates
        << ", \"model_update_skips\": " << t.estimator_counters.model_update_skips
        << ", \"model_skips\": {\"feature_missing\": "
        << t.estimator_counters.model_skips_feature_missing
        << ", \"low_parallax\": " << t.estimator_counters.model_skips_low_parallax
        << ", \"degenerate\": " << t.estimator_counters.model_skips_degenerate << "}"
        << ", \"features_used\": " << t.estimator_counters.features_used
        << ", \"features_gated\": " << t.estimator_counters.features_gated
        << ", \"gate_overrides\": " << t.estimator_counters.gate_overrides
        << ", \"reinitialisations\": " << t.estimator_counters.reinitialisations
        << ", \"pose_reseeds\": " << t.estimator_counters.pose_reseeds
        << ", \"model_rmse_at_servo_mm\": "
        << Json(t.model_rmse_at_servo >= 0.0 ? kMm * t.model_rmse_at_servo : std::nan(""))
        << ", \"final_model_rmse_mm\": "
        << Json(t.final_model_rmse >= 0.0 ? kMm * t.final_model_rmse : std::nan(""))
        << ", \"features_lost_percent\": " << Json(100.0 * t.features_lost_fraction)
        << ", \"modes\": [";
    for (size_t m = 0; m < t.modes.size(); ++m) {
      out << (m ? ", " : "") << "{\"mode\": " << JsonString(ToString(t.modes[m].mode))
          << ", \"start_s\": " << Json(t.modes[m].start) << ", \"end_s\": " << Json(t.modes[m].end)
          << ", \"message\": " << JsonString(t.modes[m].reason) << "}";
    }
    out << "], \"controller_events\": [";
    bool first_event = true;
    for (const ClosedLoopEvent& event : t.events) {
      if (event.source != "controller") continue;
      out << (first_event ? "" : ", ") << "{\"t_s\": " << Json(event.t)
          << ", \"text\": " << JsonString(event.text) << "}";
      first_event = false;
    }
    // The hand-eye refinement's story: every adjustment's figures and verdict.
    out << "], \"hand_eye_events\": [";
    first_event = true;
    for (const ClosedLoopEvent& event : t.events) {
      if (event.source != "estimator:hand_eye") continue;
      out << (first_event ? "" : ", ") << "{\"t_s\": " << Json(event.t)
          << ", \"text\": " << JsonString(event.text) << "}";
      first_event = false;
    }
    out << "], \"history\": {\"t_s\": [";
    const auto series = [&](const char* name, const auto& value) {
      out << "], \"" << name << "\": [";
      for (size_t k = 0; k < t.history.size(); ++k) out << (k ? ", " : "") << value(t.history[k]);
    };
    for (size_t k = 0; k < t.history.size(); ++k) out << (k ? ", " : "") << Json(t.history[k].t);
    series("mode", [](const ClosedLoopSample& h) { return JsonString(ToString(h.mode)); });
    series("error_mm", [](const ClosedLoopSample& h) { return Json(kMm * h.translation_error); });
    series("error_deg", [](const ClosedLoopSample& h) { return Json(kDeg * h.rotation_error); });
    series("pose_error_mm", [](const ClosedLoopSample& h) {
      return Json(h.pose_translation_error >= 0.0 ? kMm * h.pose_translation_error : std::nan(""));
    });
    series("pose_error_deg", [](const ClosedLoopSample& h) {
      return Json(h.pose_rotation_error >= 0.0 ? kDeg * h.pose_rotation_error : std::nan(""));
    });
    series("model_rmse_mm", [](const ClosedLoopSample& h) {
      return Json(h.model_rmse >= 0.0 ? kMm * h.model_rmse : std::nan(""));
    });
    out << "]}}";
  }
  out << "\n  ]\n}\n";
}

}  // namespace pbvs
