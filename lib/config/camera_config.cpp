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

#include "config/yaml_fields.h"

namespace pbvs {

// The inline form's keys, all required, once (config/yaml_fields.h).
template <typename Archive>
void Serialize(Archive* a, CameraIntrinsics* k) {
  const auto positive = [](auto value) { return value > 0; };
  a->VisitChecked("px", &k->px, "a finite number > 0", positive, Presence::kRequired);
  a->VisitChecked("py", &k->py, "a finite number > 0", positive, Presence::kRequired);
  a->Visit("u0", &k->u0, Presence::kRequired);
  a->Visit("v0", &k->v0, Presence::kRequired);
  a->VisitChecked("width", &k->width, "an integer > 0", positive, Presence::kRequired);
  a->VisitChecked("height", &k->height, "an integer > 0", positive, Presence::kRequired);
}

// The camera file's own keys; `intrinsics` has two forms and is read by the loader.
template <typename Archive>
void Serialize(Archive* a, CameraConfig* c) {
  a->VisitPose("X_EC", &c->X_EC);
  a->VisitChecked("pixel_noise_std", &c->pixel_noise_std, "a finite number > 0 (pixels)",
                  [](double value) { return value > 0.0; });
}

namespace {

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

}  // namespace

CameraIntrinsics LoadCameraIntrinsics(const YamlReader& camera_section) {
  if (!camera_section.Has("visp_xml")) {
    CameraIntrinsics intrinsics;
    ReadYamlFields(camera_section, &intrinsics);
    return intrinsics;
  }
  camera_section.RejectUnknownKeys(kVispKeys);
  return LoadVispIntrinsics(camera_section);
}

CameraConfig LoadCameraConfig(const std::string& path) {
  return LoadCameraConfig(YamlReader::FromFile(path));
}

CameraConfig LoadCameraConfig(const YamlReader& reader) {
  const bool has_section = reader.Has("intrinsics");
  const bool has_xml = reader.Has("visp_xml");
  std::vector<std::string> intrinsics_keys = {"intrinsics"};
  if (has_xml) intrinsics_keys.insert(intrinsics_keys.end(), kVispKeys.begin(), kVispKeys.end());
  CameraConfig config;
  if (has_section && has_xml) {
    reader.Fail("intrinsics", "either an 'intrinsics' section or a top-level 'visp_xml'", "both");
  }
  if (!has_section && !has_xml) {
    reader.Fail("intrinsics", "an 'intrinsics' section or a top-level 'visp_xml'",
                "nothing (key missing)");
  }
  ReadYamlFields(reader, &config, intrinsics_keys);
  config.intrinsics =
      has_section ? LoadCameraIntrinsics(reader.Child("intrinsics")) : LoadVispIntrinsics(reader);
  return config;
}

std::string CameraConfigToYaml(const CameraConfig& config) {
  return "intrinsics:\n" + WriteYamlFields(config.intrinsics, /*indent=*/2) +
         WriteYamlFields(config);
}

}  // namespace pbvs
