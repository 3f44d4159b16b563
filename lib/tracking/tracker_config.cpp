#include "tracking/tracker_config.h"

#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "config/camera_config.h"
#include "config/target_config.h"
#include "config/yaml_format.h"

namespace pbvs {
namespace {

constexpr char kAutoThreshold[] = "auto";

const char* Bool(bool value) { return value ? "true" : "false"; }

DotTrackerOptions LoadDotOptions(const YamlReader& section) {
  section.RejectUnknownKeys(
      {"threshold", "area_ratio_threshold", "min_area_px", "max_area_px", "min_fill_ratio",
       "max_aspect_ratio", "max_area_change", "max_motion_px", "default_window_half_size_px",
       "border_margin_px", "subpixel_refinement", "refine_margin_px", "min_contrast",
       "ellipsoid_shape_precision", "ellipsoid_bad_points_fraction", "size_precision"});
  DotTrackerOptions o;
  const std::string threshold = section.GetString("threshold", kAutoThreshold);
  if (threshold == kAutoThreshold) {
    o.threshold = -1;
  } else {
    o.threshold = section.GetInt("threshold");
    if (o.threshold < 0 || o.threshold > 254) {
      section.Fail("threshold", "'auto' or a gray level in [0, 254]", threshold);
    }
  }
  o.area_ratio_threshold = section.GetDouble("area_ratio_threshold", o.area_ratio_threshold);
  o.min_area_px = section.GetDouble("min_area_px", o.min_area_px);
  o.max_area_px = section.GetDouble("max_area_px", o.max_area_px);
  o.min_fill_ratio = section.GetDouble("min_fill_ratio", o.min_fill_ratio);
  o.max_aspect_ratio = section.GetDouble("max_aspect_ratio", o.max_aspect_ratio);
  o.max_area_change = section.GetDouble("max_area_change", o.max_area_change);
  o.max_motion_px = section.GetDouble("max_motion_px", o.max_motion_px);
  o.default_window_half_size_px =
      section.GetDouble("default_window_half_size_px", o.default_window_half_size_px);
  o.border_margin_px = section.GetInt("border_margin_px", o.border_margin_px);
  o.subpixel_refinement = section.GetBool("subpixel_refinement", o.subpixel_refinement);
  o.refine_margin_px = section.GetDouble("refine_margin_px", o.refine_margin_px);
  o.min_contrast = section.GetDouble("min_contrast", o.min_contrast);
  o.ellipsoid_shape_precision =
      section.GetDouble("ellipsoid_shape_precision", o.ellipsoid_shape_precision);
  o.ellipsoid_bad_points_fraction =
      section.GetDouble("ellipsoid_bad_points_fraction", o.ellipsoid_bad_points_fraction);
  o.size_precision = section.GetDouble("size_precision", o.size_precision);
  section.Check("", "valid dot tracker options", [&] { o.Validate(); });
  return o;
}

AprilTagTrackerOptions LoadAprilTagOptions(const YamlReader& section) {
  section.RejectUnknownKeys({"quad_decimate", "quad_sigma", "num_threads", "refine_edges",
                             "decode_sharpening", "centre"});
  AprilTagTrackerOptions o;
  o.quad_decimate = section.GetDouble("quad_decimate", o.quad_decimate);
  o.quad_sigma = section.GetDouble("quad_sigma", o.quad_sigma);
  o.num_threads = section.GetInt("num_threads", o.num_threads);
  o.refine_edges = section.GetBool("refine_edges", o.refine_edges);
  o.decode_sharpening = section.GetDouble("decode_sharpening", o.decode_sharpening);
  const std::string centre = section.GetString("centre", "diagonals");
  if (centre == "diagonals") {
    o.centre = TagCentreMethod::kDiagonals;
  } else if (centre == "detector") {
    o.centre = TagCentreMethod::kDetector;
  } else {
    section.Fail("centre", "'diagonals' or 'detector'", "'" + centre + "'");
  }
  section.Check("", "valid AprilTag tracker options", [&] { o.Validate(); });
  return o;
}

}  // namespace

std::string ToString(TrackerMode mode) { return mode == TrackerMode::kDots ? "dots" : "apriltag"; }

TrackerMode ParseTrackerMode(const std::string& text) {
  if (text == "dots") return TrackerMode::kDots;
  if (text == "apriltag") return TrackerMode::kAprilTag;
  throw std::invalid_argument("tracker mode: expected 'dots' or 'apriltag', received '" + text +
                              "'");
}

TrackerConfig LoadTrackerConfig(const std::string& path) {
  return LoadTrackerConfig(YamlReader::FromFile(path));
}

TrackerConfig LoadTrackerConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys(
      {"bus", "camera", "mode", "target", "prediction_max_age_s", "dots", "apriltag"});
  TrackerConfig config;
  config.bus = BusConfigOf(reader);
  const std::string mode = reader.GetString("mode", ToString(config.mode));
  try {
    config.mode = ParseTrackerMode(mode);
  } catch (const std::invalid_argument&) {
    reader.Fail("mode", "'dots' or 'apriltag'", "'" + mode + "'");
  }
  if (reader.Has("camera")) {
    config.camera_file = reader.GetPath("camera");
    const CameraConfig camera = LoadCameraConfig(config.camera_file);
    config.camera_width = camera.intrinsics.width;
    config.camera_height = camera.intrinsics.height;
  }
  config.target_file = reader.GetPath("target");
  const TargetConfig target = LoadTargetConfig(config.target_file);
  config.labels = target.labels;
  config.dot_diameters = target.dot_diameters;
  config.prediction_max_age_s =
      reader.GetDouble("prediction_max_age_s", config.prediction_max_age_s);
  if (!(config.prediction_max_age_s > 0.0)) {
    reader.Fail("prediction_max_age_s", "an age > 0 s",
                FormatYamlNumber(config.prediction_max_age_s));
  }
  if (reader.Has("dots")) config.dots = LoadDotOptions(reader.Child("dots"));
  if (reader.Has("apriltag")) config.apriltag = LoadAprilTagOptions(reader.Child("apriltag"));
  // The selected front-end checks its options against the target (labels, diameters).
  reader.Check("", "a " + ToString(config.mode) + " tracker that fits '" + config.target_file + "'",
               [&] { MakeFeatureTracker(config); });
  return config;
}

std::string TrackerConfigToYaml(const TrackerConfig& c) {
  std::ostringstream out;
  const DotTrackerOptions& d = c.dots;
  const AprilTagTrackerOptions& a = c.apriltag;
  if (!c.camera_file.empty()) {
    out << "camera: " << c.camera_file << "  # " << c.camera_width << "x" << c.camera_height
        << " images\n";
  }
  out << "mode: " << ToString(c.mode) << "\n"
      << "target: " << c.target_file << "\n"
      << "prediction_max_age_s: " << FormatYamlNumber(c.prediction_max_age_s) << "\n"
      << "dots: {threshold: "
      << (d.threshold < 0 ? std::string(kAutoThreshold) : std::to_string(d.threshold))
      << ", area_ratio_threshold: " << FormatYamlNumber(d.area_ratio_threshold)
      << ", min_area_px: " << FormatYamlNumber(d.min_area_px)
      << ", max_area_px: " << FormatYamlNumber(d.max_area_px)
      << ", min_fill_ratio: " << FormatYamlNumber(d.min_fill_ratio)
      << ", max_aspect_ratio: " << FormatYamlNumber(d.max_aspect_ratio)
      << ", max_area_change: " << FormatYamlNumber(d.max_area_change)
      << ", max_motion_px: " << FormatYamlNumber(d.max_motion_px)
      << ", default_window_half_size_px: " << FormatYamlNumber(d.default_window_half_size_px)
      << ", border_margin_px: " << d.border_margin_px
      << ", subpixel_refinement: " << Bool(d.subpixel_refinement)
      << ", refine_margin_px: " << FormatYamlNumber(d.refine_margin_px)
      << ", min_contrast: " << FormatYamlNumber(d.min_contrast)
      << ", ellipsoid_shape_precision: " << FormatYamlNumber(d.ellipsoid_shape_precision)
      << ", ellipsoid_bad_points_fraction: " << FormatYamlNumber(d.ellipsoid_bad_points_fraction)
      << ", size_precision: " << FormatYamlNumber(d.size_precision) << "}\n"
      << "apriltag: {quad_decimate: " << FormatYamlNumber(a.quad_decimate)
      << ", quad_sigma: " << FormatYamlNumber(a.quad_sigma) << ", num_threads: " << a.num_threads
      << ", refine_edges: " << Bool(a.refine_edges)
      << ", decode_sharpening: " << FormatYamlNumber(a.decode_sharpening)
      << ", centre: " << (a.centre == TagCentreMethod::kDiagonals ? "diagonals" : "detector")
      << "}\n";
  return out.str();
}

std::unique_ptr<FeatureTracker> MakeFeatureTracker(const TrackerConfig& config) {
  if (config.mode == TrackerMode::kDots) {
    return std::make_unique<DotTracker>(config.labels, config.dot_diameters, config.dots);
  }
  return std::make_unique<AprilTagTracker>(config.labels, config.apriltag);
}

}  // namespace pbvs
