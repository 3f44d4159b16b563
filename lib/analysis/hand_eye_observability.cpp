#include "analysis/hand_eye_observability.h"

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "geometry/so3.h"

namespace pbvs {
namespace {

constexpr double kDeg = M_PI / 180.0;

[[noreturn]] void Fail(const std::string& what, const std::string& field,
                       const std::string& expected, double received) {
  std::ostringstream msg;
  msg << what << ": " << field << ": expected " << expected << ", received " << received;
  throw std::invalid_argument(msg.str());
}

// The camera at eye_B with its optical axis through aim_B and its x axis as close to
// x_reference_B as that allows (x right, y down, z forward).
Pose AimedCamera(const Vector3& eye_B, const Vector3& aim_B, const Vector3& x_reference_B) {
  const Vector3 z = (aim_B - eye_B).normalized();
  const Vector3 x = (x_reference_B - x_reference_B.dot(z) * z).normalized();
  Matrix3 R_BC;
  R_BC << x, z.cross(x), z;
  return MakePose(R_BC, eye_B);
}

// A unit vector across `axis` (x_B's part across it, else y_B's).
Vector3 Across(const Vector3& axis) {
  const Vector3 x = Vector3::UnitX() - axis.x() * axis;
  return x.norm() > 1e-6 ? x.normalized() : (Vector3::UnitY() - axis.y() * axis).normalized();
}

std::string Millimetres(double m) {
  std::ostringstream text;
  text << std::setprecision(3) << 1e3 * m;
  return text.str();
}

}  // namespace

void HandEyeExcitationOptions::Validate() const {
  const std::string what = "hand-eye excitation options";
  auto positive = [&](const char* field, double value, const char* unit) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      Fail(what, field, std::string("a finite number > 0 ") + unit, value);
    }
  };
  positive("rate_hz", rate_hz, "Hz");
  positive("distance", distance, "m");
  positive("cone_period", cone_period, "s");
  positive("depth_period", depth_period, "s");
  positive("aim_period", aim_period, "s");
  positive("roll_period", roll_period, "s");
  if (!(cone_half_angle > 0.0 && cone_half_angle < M_PI / 2.0)) {
    Fail(what, "cone_half_angle", "an angle in (0, pi/2) rad", cone_half_angle);
  }
  if (!(depth_amplitude >= 0.0 && depth_amplitude < distance)) {
    Fail(what, "depth_amplitude", "a depth in [0, distance) m", depth_amplitude);
  }
  if (!(aim_amplitude >= 0.0) || !std::isfinite(aim_amplitude)) {
    Fail(what, "aim_amplitude", "a finite number >= 0 m", aim_amplitude);
  }
  if (!(roll_amplitude >= 0.0 && roll_amplitude < M_PI)) {
    Fail(what, "roll_amplitude", "an angle in [0, pi) rad", roll_amplitude);
  }
}

std::string HandEyeExcitationOptions::Describe() const {
  std::ostringstream text;
  text << std::setprecision(3) << (single_axis ? "swing +-" : "cone ")
       << cone_half_angle / kDeg << " deg " << cone_period << " s at " << distance << " m";
  if (depth_amplitude > 0.0) {
    text << "; depth +-" << Millimetres(depth_amplitude) << " mm " << depth_period << " s";
  }
  if (aim_amplitude > 0.0) {
    text << "; aim +-" << Millimetres(aim_amplitude) << " mm " << aim_period << " s";
  }
  if (roll_amplitude > 0.0) text << "; roll +-" << roll_amplitude / kDeg << " deg " << roll_period << " s";
  return text.str();
}

std::vector<Pose> ExcitationCameraPoses(const HandEyeExcitationOptions& options,
                                        const Vector3& centre_B, const Vector3& axis_B,
                                        int frames) {
  options.Validate();
  if (frames < 0) Fail("hand-eye excitation", "frames", "a count >= 0", frames);
  if (!(axis_B.norm() > 1e-9) || !axis_B.allFinite() || !centre_B.allFinite()) {
    throw std::invalid_argument("hand-eye excitation: axis_B and centre_B: expected a finite "
                                "non-zero axis and a finite centre");
  }
  const Vector3 a = axis_B.normalized();
  const Vector3 e_u = Across(a);
  const Vector3 e_v = a.cross(e_u);
  std::vector<Pose> X_BC;
  X_BC.reserve(frames);
  for (int k = 0; k < frames; ++k) {
    const double t = k / options.rate_hz;
    auto wave = [t](double period) { return 2.0 * M_PI * t / period; };
    Vector3 direction;
    if (options.single_axis) {
      direction = Eigen::AngleAxisd(options.cone_half_angle * std::sin(wave(options.cone_period)),
                                    e_v) * a;
    } else {
      const double phase = wave(options.cone_period);
      direction = std::cos(options.cone_half_angle) * a +
                  std::sin(options.cone_half_angle) *
                      (std::cos(phase) * e_u + std::sin(phase) * e_v);
    }
    const double distance =
        options.distance + options.depth_amplitude * std::sin(wave(options.depth_period));
    const Vector3 aim = centre_B + options.aim_amplitude * (std::cos(wave(options.aim_period)) * e_u +
                                                            std::sin(wave(options.aim_period)) * e_v);
    const double roll = options.roll_amplitude * std::sin(wave(options.roll_period));
    X_BC.push_back(AimedCamera(centre_B + distance * direction, aim,
                               Eigen::AngleAxisd(roll, a) * e_u));
  }
  return X_BC;
}

std::vector<Pose> FlangePoses(const std::vector<Pose>& X_BC, const Pose& X_EC) {
  const Pose X_CE = X_EC.inverse();
  std::vector<Pose> X_BE;
  X_BE.reserve(X_BC.size());
  for (const Pose& X : X_BC) X_BE.push_back(X * X_CE);
  return X_BE;
}

HandEyeExcitationOptions RichHandEyeExcitation() {
  HandEyeExcitationOptions options;
  options.depth_amplitude = 0.04;
  options.aim_amplitude = 0.02;
  options.roll_amplitude = 20.0 * kDeg;
  return options;
}

Pose StudyTargetPose() {
  return MakePose(Eigen::AngleAxisd(0.4, Vector3::UnitZ()).toRotationMatrix(),
                  Vector3(0.35, 0.05, 0.0));
}

void HandEyeObservabilityOptions::Validate() const {
  const std::string what = "hand-eye observability options";
  if (!(pixel_std > 0.0) || !std::isfinite(pixel_std)) {
    Fail(what, "pixel_std", "a finite number > 0 px", pixel_std);
  }
  if (frames.empty()) Fail(what, "frames", "at least one duration", 0);
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i] < 1) Fail(what, "frames[" + std::to_string(i) + "]", "a count >= 1", frames[i]);
  }
  excitation.Validate();
  CheckRigid(X_BO, what + ": X_BO");
  if (!(line_of_sight_B.norm() > 1e-9) || !line_of_sight_B.allFinite()) {
    Fail(what, "line_of_sight_B", "a finite non-zero axis, norm", line_of_sight_B.norm());
  }
  if (!(known_length_std > 0.0) || !std::isfinite(known_length_std)) {
    Fail(what, "known_length_std", "a finite std > 0 m", known_length_std);
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    Fail(what, "rank_tolerance", "a number in (0, 1)", rank_tolerance);
  }
}

std::vector<HandEyeObservabilityRow> RunHandEyeObservabilityStudy(const PinholeCamera& camera,
                                                          const TargetLayout& layout,
                                                          const Eigen::Matrix3Xd& points_O,
                                                          const Pose& X_EC,
                                                          const HandEyeObservabilityOptions& options) {
  options.Validate();
  const Vector3 centre_B = options.X_BO * Vector3(points_O.rowwise().mean());
  HandEyeExcitationOptions cone = options.excitation;
  cone.single_axis = false;
  cone.depth_amplitude = 0.0;
  cone.aim_amplitude = 0.0;
  HandEyeExcitationOptions swing = cone;
  swing.single_axis = true;
  swing.roll_amplitude = 0.0;
  HandEyeBoundOptions plain;
  plain.pixel_std = options.pixel_std;
  plain.rank_tolerance = options.rank_tolerance;
  HandEyeBoundOptions known = plain;
  known.known_distances.push_back(
      {layout.origin_index(), layout.axis_index(), options.known_length_std});
  const std::string length = "; length " + std::to_string(layout.origin_label()) + "-" +
                             std::to_string(layout.axis_label()) + " known to " +
                             Millimetres(options.known_length_std) + " mm";
  struct Case {
    const char* label;
    const HandEyeExcitationOptions& excitation;
    const HandEyeBoundOptions& bound;
    std::string suffix;
  };
  const std::vector<Case> cases = {{"(a) cone", cone, plain, ""},
                                   {"(b) swing", swing, plain, ""},
                                   {"(c) rich", options.excitation, plain, ""},
                                   {"(d) cone + length", cone, known, length}};
  std::vector<HandEyeObservabilityRow> rows;
  for (const int frames : options.frames) {
    for (const Case& c : cases) {
      HandEyeObservabilityRow row;
      row.label = c.label;
      row.excitation = c.excitation.Describe() + c.suffix;
      row.frames = frames;
      row.duration_s = frames / c.excitation.rate_hz;
      const std::vector<Pose> X_BE = FlangePoses(
          ExcitationCameraPoses(c.excitation, centre_B, options.line_of_sight_B, frames), X_EC);
      row.bound =
          HandEyeCramerRaoBound(camera, layout, points_O, options.X_BO, X_EC, X_BE, c.bound);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::string FormatHandEyeObservability(const std::vector<HandEyeObservabilityRow>& rows) {
  std::ostringstream out;
  out << "| case | frames | s | rank | X_EC t std x, y, z (mm) | X_EC rot std x, y, z (deg) | "
         "model std max (mm) | excitation |\n"
      << "|---|---|---|---|---|---|---|---|\n";
  auto triple = [](const Vector3& v, double unit) {
    std::ostringstream text;
    text << std::fixed << std::setprecision(3) << v.x() / unit << ", " << v.y() / unit << ", "
         << v.z() / unit;
    return text.str();
  };
  for (const HandEyeObservabilityRow& row : rows) {
    const HandEyeBound& b = row.bound;
    out << "| " << row.label << " | " << row.frames << " | " << std::fixed << std::setprecision(2)
        << row.duration_s << " | " << b.analysis.rank << " of " << b.analysis.num_unknowns
        << " | ";
    if (b.analysis.full_rank()) {
      out << triple(b.X_EC_translation_std, 1e-3) << " | " << triple(b.X_EC_rotation_std, kDeg)
          << " | " << std::setprecision(3) << 1e3 * b.model_std.maxCoeff();
    } else {
      out << "- | - | -";
    }
    out << " | " << row.excitation << " |\n";
  }
  bool first = true;
  for (const HandEyeObservabilityRow& row : rows) {
    for (const NullDirection& d : row.bound.analysis.null_directions) {
      if (first) out << "\nUnobserved directions (m and rad; images unchanged to first order):\n";
      first = false;
      out << "- " << row.label << ", " << row.frames << " frames: " << d.description << "\n";
    }
  }
  return out.str();
}

}  // namespace pbvs
