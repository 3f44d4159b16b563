#pragma once
// What the random scenes of the estimator study are drawn from (experiment/
// scene_distribution.h draws them; a dekf scenario's `scene_distribution:` block sets these).

#include <vector>

namespace pbvs {

enum class SceneMotionFamily {
  kEllipse,     // camera centre on an ellipse in a horizontal plane, fixed line of sight
  kCone,        // camera centre on a cone about the line of sight, looking at the target
  kJointSines,  // every joint a sum of three sines about the central view
};
const char* ToString(SceneMotionFamily family);

struct SceneDistributionOptions {
  int min_features = 4;             // p
  int max_features = 8;
  double min_extent = 0.04;         // m, side of the square the features spread over
  double max_extent = 0.15;
  double max_height = 0.04;         // m, features stand 0..h above the table, h in
  double min_relief = 0.003;        //   [min, max]; at least min_relief off their best plane
  double min_fov_deg = 40.0;        // horizontal field of view
  double max_fov_deg = 70.0;
  double max_principal_offset = 0.05;  // share of width / height
  double max_camera_offset = 0.03;     // m, per axis, added to the base X_EC's translation
  double max_camera_tilt_deg = 10.0;   // of z_C against the base X_EC (any roll about z_C)
  double min_fill = 0.3;               // share of the image's smaller side the target spans
  double max_fill = 0.6;               //   at the centre of the motion
  double max_view_tilt_deg = 20.0;     // of the central line of sight from the vertical
  double max_placement_offset = 0.08;  // m, per horizontal axis from the base X_BO
  double min_parallax_deg = 10.0;      // at the target, between opposite views
  double max_parallax_deg = 25.0;
  double min_period = 3.0;             // s
  double max_period = 8.0;
  double min_status_rate = 50.0;       // Hz, ROBOT_STATUS, log-uniform
  double max_status_rate = 1000.0;
  int min_encoder_bits = 14;           // encoder step 2 pi / 2^bits
  int max_encoder_bits = 20;
  double image_margin_px = 10.0;       // every feature this far inside the image
  std::vector<SceneMotionFamily> families = {SceneMotionFamily::kEllipse,
                                             SceneMotionFamily::kCone,
                                             SceneMotionFamily::kJointSines};
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

}  // namespace pbvs
