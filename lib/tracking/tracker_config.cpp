#include "tracking/tracker_config.h"

#include <stdexcept>

#include "config/camera_config.h"
#include "config/target_config.h"
#include "config/yaml_fields.h"
#include "config/yaml_format.h"

namespace pbvs {

// Each options struct's keys, once (config/yaml_fields.h).
template <typename Archive>
void Serialize(Archive* a, DotTrackerOptions* o) {
  a->VisitIntOrAuto("threshold", &o->threshold, 0, 254, "'auto' or a gray level in [0, 254]");
  a->Visit("area_ratio_threshold", &o->area_ratio_threshold);
  a->Visit("min_area_px", &o->min_area_px);
  a->Visit("max_area_px", &o->max_area_px);
  a->Visit("min_fill_ratio", &o->min_fill_ratio);
  a->Visit("max_aspect_ratio", &o->max_aspect_ratio);
  a->Visit("max_area_change", &o->max_area_change);
  a->Visit("max_motion_px", &o->max_motion_px);
  a->Visit("default_window_half_size_px", &o->default_window_half_size_px);
  a->Visit("border_margin_px", &o->border_margin_px);
  a->Visit("subpixel_refinement", &o->subpixel_refinement);
  a->Visit("refine_margin_px", &o->refine_margin_px);
  a->Visit("min_contrast", &o->min_contrast);
  a->Visit("ellipsoid_shape_precision", &o->ellipsoid_shape_precision);
  a->Visit("ellipsoid_bad_points_fraction", &o->ellipsoid_bad_points_fraction);
  a->Visit("size_precision", &o->size_precision);
}

template <typename Archive>
void Serialize(Archive* a, AprilTagTrackerOptions* o) {
  a->Visit("quad_decimate", &o->quad_decimate);
  a->Visit("quad_sigma", &o->quad_sigma);
  a->Visit("num_threads", &o->num_threads);
  a->Visit("refine_edges", &o->refine_edges);
  a->Visit("decode_sharpening", &o->decode_sharpening);
  a->VisitEnum("centre", &o->centre,
               EnumNames<TagCentreMethod>{{TagCentreMethod::kDiagonals, "diagonals"},
                                          {TagCentreMethod::kDetector, "detector"}});
}

// The tracker's own keys; camera and target are file references, bus its own section.
template <typename Archive>
void Serialize(Archive* a, TrackerConfig* c) {
  a->VisitEnum("mode", &c->mode,
               EnumNames<TrackerMode>{{TrackerMode::kDots, "dots"},
                                      {TrackerMode::kAprilTag, "apriltag"}});
  a->Visit("prediction_max_age_s", &c->prediction_max_age_s);
  a->VisitChild("dots", &c->dots, "valid dot tracker options");
  a->VisitChild("apriltag", &c->apriltag, "valid AprilTag tracker options");
}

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
  TrackerConfig config;
  ReadYamlFields(reader, &config, {"bus", "camera", "target"});
  config.bus = BusConfigOf(reader);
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
  if (!(config.prediction_max_age_s > 0.0)) {
    reader.Fail("prediction_max_age_s", "an age > 0 s",
                FormatYamlNumber(config.prediction_max_age_s));
  }
  // The selected front-end checks its options against the target (labels, diameters).
  reader.Check("", "a " + ToString(config.mode) + " tracker that fits '" + config.target_file + "'",
               [&] { MakeFeatureTracker(config); });
  return config;
}

std::string TrackerConfigToYaml(const TrackerConfig& c) {
  std::string text;
  if (!c.camera_file.empty()) {
    text += "camera: " + c.camera_file + "  # " + std::to_string(c.camera_width) + "x" +
            std::to_string(c.camera_height) + " images\n";
  }
  return text + "target: " + c.target_file + "\n" + WriteYamlFields(c);
}

std::unique_ptr<FeatureTracker> MakeFeatureTracker(const TrackerConfig& config) {
  if (config.mode == TrackerMode::kDots) {
    return std::make_unique<DotTracker>(config.labels, config.dot_diameters, config.dots);
  }
  return std::make_unique<AprilTagTracker>(config.labels, config.apriltag);
}

}  // namespace pbvs
