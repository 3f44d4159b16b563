#include "config/camera_config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

const std::string kConfigDir = std::string(PBVS_SOURCE_DIR) + "/config";
const std::string kVispXml = kConfigDir + "/camera_visp.xml";

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

template <typename Body>
std::string ErrorOf(Body body) {
  try {
    body();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError, none was thrown";
  return "";
}

YamlReader Read(const std::string& text) { return YamlReader::FromString(text, "cam.yaml"); }

CameraIntrinsics IntrinsicsOf(const std::string& section_text) {
  return LoadCameraIntrinsics(Read("intrinsics: " + section_text + "\n").Child("intrinsics"));
}

void ExpectIntrinsics(const CameraIntrinsics& k, double px, double py, double u0, double v0,
                      int width, int height) {
  EXPECT_EQ(k.px, px);
  EXPECT_EQ(k.py, py);
  EXPECT_EQ(k.u0, u0);
  EXPECT_EQ(k.v0, v0);
  EXPECT_EQ(k.width, width);
  EXPECT_EQ(k.height, height);
}

TEST(CameraConfigTest, InlineIntrinsics) {
  ExpectIntrinsics(
      IntrinsicsOf("{px: 810.5, py: 790, u0: 300.25, v0: 250, width: 1280, height: 720}"),
      810.5, 790.0, 300.25, 250.0, 1280, 720);
}

TEST(CameraConfigTest, InlineIntrinsicsErrors) {
  const std::string full = "px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480";
  EXPECT_EQ(ErrorOf([] { IntrinsicsOf("{px: -3, py: 800, u0: 0, v0: 0, width: 1, height: 1}"); }),
            "cam.yaml: key 'intrinsics.px': expected a finite number > 0, received -3");
  EXPECT_EQ(ErrorOf([] { IntrinsicsOf("{px: 8, py: 0, u0: 0, v0: 0, width: 1, height: 1}"); }),
            "cam.yaml: key 'intrinsics.py': expected a finite number > 0, received 0");
  EXPECT_EQ(ErrorOf([] { IntrinsicsOf("{px: 8, py: 8, u0: 0, v0: 0, width: 0, height: 1}"); }),
            "cam.yaml: key 'intrinsics.width': expected an integer > 0, received 0");
  EXPECT_EQ(ErrorOf([] { IntrinsicsOf("{px: 8, py: 8, u0: 0, v0: 0, width: 6, height: -2}"); }),
            "cam.yaml: key 'intrinsics.height': expected an integer > 0, received -2");
  EXPECT_EQ(ErrorOf([] { IntrinsicsOf("{px: 8, py: 8, u0: 0, v0: 0, width: 6.5, height: 2}"); }),
            "cam.yaml: key 'intrinsics.width': expected an integer, received 6.5");
  EXPECT_EQ(ErrorOf([] { IntrinsicsOf("{px: 8, py: 8, u0: .nan, v0: 0, width: 6, height: 2}"); }),
            "cam.yaml: key 'intrinsics.u0': expected a finite number, received .nan");
  EXPECT_EQ(ErrorOf([] { IntrinsicsOf("{px: 8, py: 8, u0: 1, width: 6, height: 2}"); }),
            "cam.yaml: key 'intrinsics.v0': expected a value, received nothing (key missing)");
  const std::string typo = ErrorOf([&] { IntrinsicsOf("{" + full + ", kud: 0.1}"); });
  EXPECT_TRUE(Contains(typo, "key 'intrinsics.kud'"));
  EXPECT_TRUE(Contains(typo, "{px, py, u0, v0, width, height}"));
}

TEST(CameraConfigTest, VispXmlIntrinsics) {
  // The shipped XML also holds a model with distortion; the one without must be picked.
  ExpectIntrinsics(IntrinsicsOf("{visp_xml: " + kVispXml + ", camera_name: pbvs_wrist_camera}"),
                   800.0, 800.0, 320.0, 240.0, 640, 480);
  ExpectIntrinsics(IntrinsicsOf("{visp_xml: " + kVispXml +
                                ", camera_name: pbvs_wrist_camera, projection: "
                                "without_distortion}"),
                   800.0, 800.0, 320.0, 240.0, 640, 480);
}

TEST(CameraConfigTest, VispXmlPathIsRelativeToTheYamlFile) {
  // A file elsewhere than the working directory, naming the XML beside it.
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "pbvs_camera_config_relative_xml";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kVispXml, dir / "calibration.xml");
  const std::string file = (dir / "camera.yaml").string();
  std::ofstream(file) << "visp_xml: calibration.xml\n"
                      << "camera_name: pbvs_wrist_camera\n"
                      << "X_EC: {translation: [0, 0, 0], rpy: [0, 0, 0]}\n";
  const CameraConfig config = LoadCameraConfig(file);
  ExpectIntrinsics(config.intrinsics, 800.0, 800.0, 320.0, 240.0, 640, 480);
  std::filesystem::remove_all(dir);
}

TEST(CameraConfigTest, VispXmlErrors) {
  const std::string wrong_name =
      ErrorOf([] { IntrinsicsOf("{visp_xml: " + kVispXml + ", camera_name: other}"); });
  EXPECT_TRUE(Contains(wrong_name, "cam.yaml: key 'intrinsics.visp_xml': expected exactly one"));
  EXPECT_TRUE(Contains(wrong_name, "named 'other'"));
  EXPECT_TRUE(Contains(wrong_name, "received none of the cameras 'pbvs_wrist_camera'"));

  const std::string missing_file =
      ErrorOf([] { IntrinsicsOf("{visp_xml: /nonexistent/cam.xml, camera_name: x}"); });
  EXPECT_TRUE(Contains(missing_file, "key 'intrinsics.visp_xml': expected a ViSP camera XML"));
  EXPECT_TRUE(Contains(missing_file, "received '/nonexistent/cam.xml' (no such file)"));

  EXPECT_EQ(ErrorOf([] {
              IntrinsicsOf("{visp_xml: " + kVispXml +
                           ", camera_name: pbvs_wrist_camera, projection: with_distortion}");
            }),
            "cam.yaml: key 'intrinsics.projection': expected 'without_distortion' (the pinhole "
            "model has no lens distortion), received 'with_distortion'");

  EXPECT_TRUE(Contains(ErrorOf([] { IntrinsicsOf("{visp_xml: " + kVispXml + "}"); }),
                       "key 'intrinsics.camera_name': expected a value, received nothing"));

  const std::string mixed = ErrorOf(
      [] { IntrinsicsOf("{visp_xml: " + kVispXml + ", camera_name: pbvs_wrist_camera, px: 1}"); });
  EXPECT_TRUE(Contains(mixed, "key 'intrinsics.px'"));
  EXPECT_TRUE(Contains(mixed, "{visp_xml, camera_name, projection}"));
}

TEST(CameraConfigTest, ShippedCameraYaml) {
  const CameraConfig config = LoadCameraConfig(kConfigDir + "/camera.yaml");
  ExpectIntrinsics(config.intrinsics, 800.0, 800.0, 320.0, 240.0, 640, 480);
  EXPECT_NO_THROW(config.intrinsics.Validate());
  EXPECT_EQ(config.pixel_noise_std, 0.5);
  EXPECT_TRUE(config.X_EC.translation().isApprox(Vector3(0.0, 0.045, 0.03)));
  // The optical axis stays along the flange z axis; camera x is turned onto flange y.
  const Matrix3 R_EC = config.X_EC.linear();
  EXPECT_LT((R_EC.col(2) - Vector3::UnitZ()).norm(), 1e-12);
  EXPECT_LT((R_EC.col(0) - Vector3::UnitY()).norm(), 1e-12);
  EXPECT_LT((R_EC - RotationFromRpy(Vector3(M_PI / 2, 0, 0))).norm(), 1e-12);
}

TEST(CameraConfigTest, ShippedCameraYamlAndXmlAgree) {
  const CameraConfig from_yaml = LoadCameraConfig(kConfigDir + "/camera.yaml");
  const CameraIntrinsics from_xml =
      IntrinsicsOf("{visp_xml: " + kVispXml + ", camera_name: pbvs_wrist_camera}");
  const CameraIntrinsics& k = from_yaml.intrinsics;
  ExpectIntrinsics(from_xml, k.px, k.py, k.u0, k.v0, k.width, k.height);
}

TEST(CameraConfigTest, TopLevelVispXmlAndDefaults) {
  const CameraConfig config = LoadCameraConfig(
      Read("visp_xml: " + kVispXml + "\ncamera_name: pbvs_wrist_camera\n" +
           "X_EC: {translation: [0.1, 0, 0], rpy: [0, 0, 0]}\n"));
  ExpectIntrinsics(config.intrinsics, 800.0, 800.0, 320.0, 240.0, 640, 480);
  EXPECT_EQ(config.pixel_noise_std, CameraConfig().pixel_noise_std);
  EXPECT_TRUE(config.X_EC.isApprox(MakePose(Matrix3::Identity(), Vector3(0.1, 0, 0))));
}

TEST(CameraConfigTest, CameraConfigErrors) {
  const std::string intrinsics = "intrinsics: {px: 8, py: 8, u0: 4, v0: 3, width: 8, height: 6}\n";
  const std::string pose = "X_EC: {translation: [0, 0, 0], rpy_deg: [0, 0, 0]}\n";
  EXPECT_EQ(ErrorOf([&] { LoadCameraConfig(Read(intrinsics + pose + "pixel_noise_std: 0\n")); }),
            "cam.yaml: key 'pixel_noise_std': expected a finite number > 0 (pixels), received 0");
  EXPECT_EQ(ErrorOf([&] { LoadCameraConfig(Read(intrinsics)); }),
            "cam.yaml: key 'X_EC': expected a value, received nothing (key missing)");
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadCameraConfig(Read(pose)); }),
                       "key 'intrinsics': expected an 'intrinsics' section or a top-level "
                       "'visp_xml', received nothing (key missing)"));
  EXPECT_TRUE(Contains(
      ErrorOf([&] { LoadCameraConfig(Read(intrinsics + pose + "visp_xml: a.xml\n")); }),
      "received both"));
  const std::string typo =
      ErrorOf([&] { LoadCameraConfig(Read(intrinsics + pose + "X_CE: 1\n")); });
  EXPECT_TRUE(Contains(typo, "key 'X_CE'"));
  EXPECT_TRUE(Contains(typo, "{X_EC, pixel_noise_std, intrinsics}"));
  EXPECT_TRUE(Contains(ErrorOf([] { LoadCameraConfig(std::string("/nonexistent/camera.yaml")); }),
                       "cannot open config file '/nonexistent/camera.yaml'"));
}

TEST(CameraConfigTest, YamlEchoReadsBack) {
  const CameraConfig config = LoadCameraConfig(kConfigDir + "/camera.yaml");
  const CameraConfig echoed = LoadCameraConfig(Read(CameraConfigToYaml(config)));
  const CameraIntrinsics& k = config.intrinsics;
  ExpectIntrinsics(echoed.intrinsics, k.px, k.py, k.u0, k.v0, k.width, k.height);
  EXPECT_EQ(echoed.pixel_noise_std, config.pixel_noise_std);
  EXPECT_TRUE(echoed.X_EC.isApprox(config.X_EC, 1e-15));
}

}  // namespace
}  // namespace pbvs
