#include "config/camera_config.h"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpXmlParserCamera.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "config/yaml_format.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

const std::vector<std::string> kInlineKeys = {"px", "py", "u0", "v0", "width", "height"};
const std::vector<std::string> kVispKeys = {"visp_xml", "camera_name", "projection"};
constexpr char kWithoutDistortion[] = "without_distortion";

// Redirects a stream into a string while alive. vpXmlParserCamera prints every camera it
// scans to std::cout and its complaints to std::cerr; they would clutter the start-up echo,
// and our ConfigError says the same more clearly. Not thread-safe: config is read at start.
class StreamCapture {
 public:
  explicit StreamCapture(std::ostream& stream) : stream_(stream), saved_(stream.rdbuf()) {
    stream_.rdbuf(captured_.rdbuf());
  }
  ~StreamCapture() { stream_.rdbuf(saved_); }
  StreamCapture(const StreamCapture&) = delete;
  StreamCapture& operator=(const StreamCapture&) = delete;
  std::string text() const { return captured_.str(); }

 private:
  std::ostream& stream_;
  std::streambuf* saved_;
  std::ostringstream captured_;
};

// The camera names ViSP reported while scanning ("Found camera with name: "x""), so that a
// wrong camera_name can be answered with the names on offer. Empty if ViSP said nothing.
std::string ListFoundCameraNames(const std::string& visp_output) {
  const std::string marker = "Found camera with name: \"";
  std::string names;
  std::istringstream lines(visp_output);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t start = line.find(marker);
    if (start == std::string::npos) continue;
    const size_t begin = start + marker.size();
    const size_t end = line.rfind('"');
    if (end == std::string::npos || end < begin) continue;
    names += (names.empty() ? "'" : ", '") + line.substr(begin, end - begin) + "'";
  }
  return names;
}

CameraIntrinsics LoadVispIntrinsics(const YamlReader& section) {
  const std::string xml_path = section.GetPath("visp_xml");
  const std::string camera_name = section.GetString("camera_name");
  const std::string projection = section.GetString("projection", kWithoutDistortion);
  if (projection != kWithoutDistortion) {
    section.Fail("projection", "'without_distortion' (the pinhole model has no lens distortion)",
                 "'" + projection + "'");
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(xml_path, error)) {
    section.Fail("visp_xml", "a ViSP camera XML file", "'" + xml_path + "' (no such file)");
  }

  vpXmlParserCamera parser;
  vpCameraParameters parameters;
  int status = vpXmlParserCamera::SEQUENCE_ERROR;
  std::string visp_output;
  {
    StreamCapture capture_out(std::cout);
    StreamCapture capture_err(std::cerr);
    // Image size 0 x 0 accepts the camera whatever its calibrated size; we take it from the
    // file instead.
    status = parser.parse(parameters, xml_path, camera_name,
                          vpCameraParameters::perspectiveProjWithoutDistortion, 0, 0);
    visp_output = capture_out.text();
  }
  if (status != vpXmlParserCamera::SEQUENCE_OK) {
    const std::string found = ListFoundCameraNames(visp_output);
    section.Fail("visp_xml",
                 "exactly one <camera> named '" + camera_name +
                     "' with a perspectiveProjWithoutDistortion <model> in '" + xml_path + "'",
                 found.empty() ? std::string("none") : "none of the cameras " + found);
  }

  CameraIntrinsics intrinsics;
  intrinsics.px = parameters.get_px();
  intrinsics.py = parameters.get_py();
  intrinsics.u0 = parameters.get_u0();
  intrinsics.v0 = parameters.get_v0();
  intrinsics.width = static_cast<int>(parser.getWidth());
  intrinsics.height = static_cast<int>(parser.getHeight());
  if (intrinsics.width <= 0 || intrinsics.height <= 0) {
    section.Fail("visp_xml",
                 "<image_width> and <image_height> > 0 for camera '" + camera_name + "' in '" +
                     xml_path + "'",
                 std::to_string(intrinsics.width) + " x " + std::to_string(intrinsics.height));
  }
  if (!(intrinsics.px > 0.0) || !(intrinsics.py > 0.0)) {
    std::ostringstream received;
    received << "px = " << intrinsics.px << ", py = " << intrinsics.py;
    section.Fail("visp_xml",
                 "px > 0 and py > 0 for camera '" + camera_name + "' in '" + xml_path + "'",
                 received.str());
  }
  return intrinsics;
}

CameraIntrinsics LoadInlineIntrinsics(const YamlReader& section) {
  CameraIntrinsics intrinsics;
  intrinsics.px = section.GetDouble("px");
  intrinsics.py = section.GetDouble("py");
  intrinsics.u0 = section.GetDouble("u0");
  intrinsics.v0 = section.GetDouble("v0");
  intrinsics.width = section.GetInt("width");
  intrinsics.height = section.GetInt("height");
  const auto require_positive = [&section](const char* key, double value) {
    if (!(value > 0.0)) section.Fail(key, "a finite number > 0", section.GetString(key));
  };
  require_positive("px", intrinsics.px);
  require_positive("py", intrinsics.py);
  const auto require_positive_int = [&section](const char* key, int value) {
    if (value <= 0) section.Fail(key, "an integer > 0", std::to_string(value));
  };
  require_positive_int("width", intrinsics.width);
  require_positive_int("height", intrinsics.height);
  return intrinsics;
}

// Either form, without checking for unknown keys (the caller knows which keys may sit
// beside the intrinsics).
CameraIntrinsics LoadIntrinsicsFrom(const YamlReader& section) {
  return section.Has("visp_xml") ? LoadVispIntrinsics(section) : LoadInlineIntrinsics(section);
}

std::string FormatVector(const Vector3& v) {
  return "[" + FormatYamlNumber(v[0]) + ", " + FormatYamlNumber(v[1]) + ", " +
         FormatYamlNumber(v[2]) + "]";
}

}  // namespace

CameraIntrinsics LoadCameraIntrinsics(const YamlReader& camera_section) {
  camera_section.RejectUnknownKeys(camera_section.Has("visp_xml") ? kVispKeys : kInlineKeys);
  return LoadIntrinsicsFrom(camera_section);
}

CameraConfig LoadCameraConfig(const std::string& path) {
  return LoadCameraConfig(YamlReader::FromFile(path));
}

CameraConfig LoadCameraConfig(const YamlReader& reader) {
  const bool has_section = reader.Has("intrinsics");
  const bool has_xml = reader.Has("visp_xml");
  std::vector<std::string> known = {"intrinsics", "X_EC", "pixel_noise_std"};
  if (has_xml) known.insert(known.end(), kVispKeys.begin(), kVispKeys.end());
  reader.RejectUnknownKeys(known);
  if (has_section && has_xml) {
    reader.Fail("intrinsics", "either an 'intrinsics' section or a top-level 'visp_xml'", "both");
  }
  if (!has_section && !has_xml) {
    reader.Fail("intrinsics", "an 'intrinsics' section or a top-level 'visp_xml'",
                "nothing (key missing)");
  }

  CameraConfig config;
  config.intrinsics =
      has_section ? LoadCameraIntrinsics(reader.Child("intrinsics")) : LoadIntrinsicsFrom(reader);
  config.X_EC = reader.GetPose("X_EC");
  config.pixel_noise_std = reader.GetDouble("pixel_noise_std", config.pixel_noise_std);
  if (!(config.pixel_noise_std > 0.0)) {
    reader.Fail("pixel_noise_std", "a finite number > 0 (pixels)",
                reader.GetString("pixel_noise_std"));
  }
  return config;
}

std::string CameraConfigToYaml(const CameraConfig& config) {
  const CameraIntrinsics& k = config.intrinsics;
  std::ostringstream out;
  out << "intrinsics:\n"
      << "  px: " << FormatYamlNumber(k.px) << "\n"
      << "  py: " << FormatYamlNumber(k.py) << "\n"
      << "  u0: " << FormatYamlNumber(k.u0) << "\n"
      << "  v0: " << FormatYamlNumber(k.v0) << "\n"
      << "  width: " << k.width << "\n"
      << "  height: " << k.height << "\n"
      << "X_EC:\n"
      << "  translation: " << FormatVector(config.X_EC.translation()) << "  # m\n"
      << "  rpy: " << FormatVector(RpyFromRotation(config.X_EC.linear())) << "  # rad\n"
      << "pixel_noise_std: " << FormatYamlNumber(config.pixel_noise_std) << "  # px\n";
  return out.str();
}

}  // namespace pbvs
