#pragma once
// Loads config/tracker.yaml: which front-end (dots or apriltag), the target file giving the
// labels (and the dot diameters that label the dots), the prediction age limit and each
// front-end's options. Every key but `target` is optional; defaults are those of the option
// structs.

#include <memory>
#include <string>
#include <vector>

#include "config/yaml_reader.h"
#include "tracking/apriltag_tracker.h"
#include "tracking/dot_tracker.h"
#include "tracking/feature_tracker.h"
#include "config/bus_config.h"

namespace pbvs {

enum class TrackerMode { kDots, kAprilTag };

// "dots" / "apriltag"; ParseTrackerMode throws std::invalid_argument("tracker mode: expected
// 'dots' or 'apriltag', received 'x'").
std::string ToString(TrackerMode mode);
TrackerMode ParseTrackerMode(const std::string& text);

struct TrackerConfig {
  BusConfig bus;  // `bus:` (config/bus.yaml), the defaults if not named
  TrackerMode mode = TrackerMode::kDots;
  std::string target_file;            // as resolved against the config file's directory
  std::vector<int> labels;            // from the target file
  std::vector<double> dot_diameters;  // m, parallel to labels
  // `camera:` (optional): the camera config whose image size bounds CAMERA_IMAGE; 0 if not
  // named (then only bus.yaml's limits apply).
  std::string camera_file;
  int camera_width = 0;   // pixels
  int camera_height = 0;  // pixels
  // A FEATURE_PREDICTION older (or newer) than this relative to the image is ignored (s).
  double prediction_max_age_s = 0.1;
  DotTrackerOptions dots;
  AprilTagTrackerOptions apriltag;
};

// Throws ConfigError naming the file and key. The options of the selected mode are also
// checked against the target (e.g. dot diameters distinct enough to label by area).
TrackerConfig LoadTrackerConfig(const std::string& path);
TrackerConfig LoadTrackerConfig(const YamlReader& reader);

// The config as YAML that LoadTrackerConfig reads back, for the start-up echo.
std::string TrackerConfigToYaml(const TrackerConfig& config);

// The front-end the config selects. Throws std::invalid_argument if its options do not fit
// the target (as after a --mode override).
std::unique_ptr<FeatureTracker> MakeFeatureTracker(const TrackerConfig& config);

}  // namespace pbvs
