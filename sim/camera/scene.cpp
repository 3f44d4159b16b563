#include "sim/camera/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/camera/apriltag_texture.h"

namespace pbvs {
namespace {

// The plate top sits this far below its marker (m): ~200 depth steps of a 24-bit buffer at
// 0.3 m, so no z-fighting, yet far too little to see.
constexpr double kPlateBelowMarker = 1e-4;
// The target z_O may lean at most this far from vertical (cos of 60 deg): the posts stand
// vertically under the plates.
constexpr double kMinUprightness = 0.5;
// Half the edge of the square table drawn when the table is textured (m).
constexpr double kTableHalfSize = 2.0;
constexpr int kTableTextureSize = 256;  // texels

std::string Millimetres(double metres) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << metres * 1e3 << " mm";
  return out.str();
}

void Require(bool ok, const std::string& field, const std::string& expected, double received) {
  if (!ok) {
    std::ostringstream message;
    message << "SceneAppearance." << field << ": expected " << expected << ", received "
            << received;
    throw std::invalid_argument(message.str());
  }
}

uint8_t GrayLevel(double gray) {
  return static_cast<uint8_t>(std::lround(std::clamp(gray, 0.0, 1.0) * 255.0));
}

// Two triangles a b c, a c d of a planar quad.
void AddQuad(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d,
             std::vector<Vector3>* vertices) {
  vertices->insert(vertices->end(), {a, b, c, a, c, d});
}

void AddFace(const SceneAppearance& appearance, double albedo, const Vector3& n_B,
             const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d,
             RenderScene* scene) {
  FlatMesh mesh;
  mesh.gray = ShadeFace(appearance, albedo, n_B);
  AddQuad(a, b, c, d, &mesh.vertices_W);
  scene->meshes.push_back(std::move(mesh));
}

// The feature's post and plate. n, x, y: z_O, x_O, y_O in B.
void AddPostAndPlate(const TargetSceneOptions& options, const Vector3& p_B, double plate_size,
                     const Vector3& x, const Vector3& y, const Vector3& n, RenderScene* scene) {
  const SceneAppearance& look = options.appearance;
  const double h = 0.5 * plate_size;
  const Vector3 top_centre = p_B - kPlateBelowMarker * n;
  const Vector3 bottom_centre = top_centre - look.plate_thickness * n;
  const std::array<Vector3, 4> top = {top_centre - h * x - h * y, top_centre + h * x - h * y,
                                      top_centre + h * x + h * y, top_centre - h * x + h * y};
  std::array<Vector3, 4> bottom;
  for (int k = 0; k < 4; ++k) bottom[k] = top[k] - look.plate_thickness * n;
  AddFace(look, look.plate_gray, n, top[0], top[1], top[2], top[3], scene);
  AddFace(look, look.plate_gray, -n, bottom[0], bottom[3], bottom[2], bottom[1], scene);
  const std::array<Vector3, 4> side_normals = {-y, x, y, -x};
  for (int k = 0; k < 4; ++k) {
    const int next = (k + 1) % 4;
    AddFace(look, look.plate_gray, side_normals[k], bottom[k], bottom[next], top[next], top[k],
            scene);
  }

  // The post: vertical, square, under the feature point, its sides along the horizontal part
  // of x_O, from the table up to the plate's underside (each top corner on that plane).
  Vector3 e1(x.x(), x.y(), 0.0);
  if (e1.norm() < 1e-6) e1 = Vector3::UnitX();
  e1.normalize();
  const Vector3 e2 = Vector3::UnitZ().cross(e1);
  const double half_post = 0.5 * look.post_scale * plate_size;
  const auto underside_z = [&](double px, double py) {
    return bottom_centre.z() -
           (n.x() * (px - bottom_centre.x()) + n.y() * (py - bottom_centre.y())) / n.z();
  };
  std::array<Vector3, 4> post_bottom, post_top;
  const std::array<std::pair<double, double>, 4> signs = {
      std::make_pair(-1.0, -1.0), std::make_pair(1.0, -1.0), std::make_pair(1.0, 1.0),
      std::make_pair(-1.0, 1.0)};
  for (int k = 0; k < 4; ++k) {
    const Vector3 offset = signs[k].first * half_post * e1 + signs[k].second * half_post * e2;
    const double px = p_B.x() + offset.x();
    const double py = p_B.y() + offset.y();
    post_bottom[k] = Vector3(px, py, options.table_height);
    post_top[k] = Vector3(px, py, underside_z(px, py));
  }
  const std::array<Vector3, 4> post_normals = {-e2, e1, e2, -e1};
  for (int k = 0; k < 4; ++k) {
    const int next = (k + 1) % 4;
    AddFace(look, look.post_gray, post_normals[k], post_bottom[k], post_bottom[next],
            post_top[next], post_top[k], scene);
  }
}

void AddDot(const SceneAppearance& look, const Vector3& p_B, double diameter, const Vector3& x,
            const Vector3& y, const Vector3& n, RenderScene* scene) {
  const int segments = look.disc_segments;
  // The polygon's radius is raised so its area equals the disc's (the tracker may size blobs).
  const double angle = 2.0 * M_PI / segments;
  const double radius =
      0.5 * diameter * std::sqrt(2.0 * M_PI / (segments * std::sin(angle)));
  FlatMesh mesh;
  mesh.gray = ShadeFace(look, look.dot_gray, n);
  for (int i = 0; i < segments; ++i) {
    const double a0 = i * angle;
    const double a1 = (i + 1) * angle;
    mesh.vertices_W.push_back(p_B);
    mesh.vertices_W.push_back(p_B + radius * (std::cos(a0) * x + std::sin(a0) * y));
    mesh.vertices_W.push_back(p_B + radius * (std::cos(a1) * x + std::sin(a1) * y));
  }
  scene->meshes.push_back(std::move(mesh));
}

void AddTag(const TargetSceneOptions& options, int label, const Vector3& p_B, const Vector3& x,
            const Vector3& y, const Vector3& n, RenderScene* scene) {
  const SceneAppearance& look = options.appearance;
  scene->textures.push_back(
      AprilTagTexture(label, GrayLevel(look.tag_black_gray), GrayLevel(look.tag_white_gray)));
  const double h = 0.5 * AprilTagQuadSize(options.tag_size);
  TexturedQuad quad;
  // Texture row 0 is the tag's top (+y_O), column 0 its left (-x_O): seen from +z_O the tag
  // reads the right way round, not mirrored, so the detector decodes it.
  quad.corners_W = {p_B - h * x + h * y, p_B + h * x + h * y, p_B + h * x - h * y,
                    p_B - h * x - h * y};
  quad.tex_coords = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0),
                     Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(0.0, 1.0)};
  quad.texture = static_cast<int>(scene->textures.size()) - 1;
  quad.gray_scale = ShadeFace(look, 1.0, n);
  scene->quads.push_back(quad);
}

// A faint, smooth, tileable texture: a few random sinusoids with whole periods per tile.
GrayTexture TableTexture(const SceneAppearance& look) {
  std::mt19937 rng(7);  // fixed: the table looks the same in every run
  std::uniform_int_distribution<int> frequency(1, 6);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  struct Wave { int fx, fy; double phase; };
  std::vector<Wave> waves;
  for (int i = 0; i < 6; ++i) waves.push_back({frequency(rng), frequency(rng) - 3, phase(rng)});
  GrayTexture texture;
  texture.width = kTableTextureSize;
  texture.height = kTableTextureSize;
  // Nearest-texel sampling halves the cost of linear filtering in llvmpipe; with texels of
  // period / 256 (0.8 mm, ~2.5 px from 0.26 m) and a smooth pattern, neighbouring texels
  // differ by well under a grey level, so no blocks show.
  texture.nearest = true;
  texture.repeat = true;
  std::vector<double> values(static_cast<size_t>(kTableTextureSize) * kTableTextureSize);
  double max_abs = 1e-12;
  for (int r = 0; r < kTableTextureSize; ++r) {
    for (int c = 0; c < kTableTextureSize; ++c) {
      double value = 0.0;
      for (const Wave& w : waves) {
        value += std::sin(2.0 * M_PI * (w.fx * c + w.fy * r) / kTableTextureSize + w.phase);
      }
      values[static_cast<size_t>(r) * kTableTextureSize + c] = value;
      max_abs = std::max(max_abs, std::abs(value));
    }
  }
  texture.pixels.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    texture.pixels[i] =
        GrayLevel(look.table_gray * (1.0 + look.table_texture_contrast * values[i] / max_abs));
  }
  return texture;
}

// Chessboard mode: the table and the board, a textured quad a millimetre above the table in
// the target's plane. Texel (c, r) of the texture is one square; square (a, b) counted from
// the board's -x_O, +y_O corner with the margin is black when a + b is odd inside it.
RenderScene BuildChessboardScene(const TargetSceneOptions& options) {
  const SceneAppearance& look = options.appearance;
  if (options.board_cols < 2 || options.board_rows < 2 || !(options.board_square > 0.0)) {
    throw std::invalid_argument(
        "BuildTargetScene: chessboard: expected at least 2 x 2 inner corners and a square > 0 "
        "m, received " + std::to_string(options.board_cols) + " x " +
        std::to_string(options.board_rows) + ", " + std::to_string(options.board_square) + " m");
  }
  const Matrix3 R_BO = options.X_BO.linear();
  const Vector3 x = R_BO.col(0), y = R_BO.col(1), n = R_BO.col(2);
  RenderScene scene;
  scene.background_gray = ShadeFace(look, look.table_gray, Vector3::UnitZ());
  // Squares: (cols + 1) x (rows + 1), and a white margin of one square around them.
  const int across = options.board_cols + 3, down = options.board_rows + 3;
  constexpr int kTexelsPerSquare = 8;
  GrayTexture texture;
  texture.width = across * kTexelsPerSquare;
  texture.height = down * kTexelsPerSquare;
  texture.nearest = true;
  texture.pixels.resize(static_cast<size_t>(texture.width) * texture.height);
  for (int r = 0; r < texture.height; ++r) {
    for (int c = 0; c < texture.width; ++c) {
      const int a = c / kTexelsPerSquare, b = r / kTexelsPerSquare;
      const bool inside = a >= 1 && a <= across - 2 && b >= 1 && b <= down - 2;
      const bool black = inside && (a + b) % 2 == 1;
      texture.pixels[static_cast<size_t>(r) * texture.width + c] =
          GrayLevel(black ? look.tag_black_gray : look.tag_white_gray);
    }
  }
  scene.textures.push_back(texture);
  const double hx = 0.5 * across * options.board_square;
  const double hy = 0.5 * down * options.board_square;
  const Vector3 c = options.X_BO.translation();
  TexturedQuad quad;
  // Row 0 at +y_O, column 0 at -x_O: read the right way round from above.
  quad.corners_W = {c - hx * x + hy * y, c + hx * x + hy * y, c + hx * x - hy * y,
                    c - hx * x - hy * y};
  quad.texture = 0;
  quad.gray_scale = ShadeFace(look, 1.0, n);
  scene.quads.push_back(quad);
  return scene;
}

}  // namespace

MarkerMode ParseMarkerMode(const std::string& text) {
  if (text == "dots") return MarkerMode::kDots;
  if (text == "apriltag") return MarkerMode::kAprilTag;
  if (text == "chessboard") return MarkerMode::kChessboard;
  throw std::invalid_argument(
      "marker mode: expected 'dots', 'apriltag' or 'chessboard', received '" + text + "'");
}

std::string MarkerModeName(MarkerMode mode) {
  switch (mode) {
    case MarkerMode::kDots: return "dots";
    case MarkerMode::kAprilTag: return "apriltag";
    case MarkerMode::kChessboard: return "chessboard";
  }
  return "unknown";
}

Eigen::Matrix3Xd ChessboardCorners_O(const TargetSceneOptions& options) {
  const int cols = options.board_cols, rows = options.board_rows;
  Eigen::Matrix3Xd corners(3, cols * rows);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      corners.col(j * cols + i) = options.board_square * Vector3(i - 0.5 * (cols - 1),
                                                                 j - 0.5 * (rows - 1), 0.0);
    }
  }
  return corners;
}

void SceneAppearance::Validate() const {
  const auto unit = [](double g) { return g >= 0.0 && g <= 1.0; };
  Require(unit(table_gray), "table_gray", "a grey level in [0, 1]", table_gray);
  Require(table_texture_contrast >= 0.0 && table_texture_contrast <= 0.5,
          "table_texture_contrast", "a relative amplitude in [0, 0.5]", table_texture_contrast);
  Require(table_texture_period > 0.0, "table_texture_period", "a length > 0 m",
          table_texture_period);
  Require(unit(post_gray), "post_gray", "a grey level in [0, 1]", post_gray);
  Require(unit(plate_gray), "plate_gray", "a grey level in [0, 1]", plate_gray);
  Require(unit(dot_gray), "dot_gray", "a grey level in [0, 1]", dot_gray);
  Require(unit(tag_black_gray), "tag_black_gray", "a grey level in [0, 1]", tag_black_gray);
  Require(unit(tag_white_gray) && tag_white_gray > tag_black_gray, "tag_white_gray",
          "a grey level in [0, 1] above tag_black_gray", tag_white_gray);
  Require(plate_scale >= 1.1, "plate_scale", "a ratio >= 1.1 (the plate must frame the dot)",
          plate_scale);
  Require(tag_plate_margin >= 0.0, "tag_plate_margin", "a length >= 0 m", tag_plate_margin);
  Require(plate_thickness > 0.0, "plate_thickness", "a length > 0 m", plate_thickness);
  Require(post_scale > 0.0 && post_scale <= 1.0, "post_scale", "a ratio in (0, 1]", post_scale);
  Require(min_clearance >= 0.0, "min_clearance", "a length >= 0 m", min_clearance);
  Require(ambient >= 0.0, "ambient", "a weight >= 0", ambient);
  Require(diffuse >= 0.0 && ambient + diffuse <= 1.0, "diffuse",
          "a weight >= 0 with ambient + diffuse <= 1 (shades never saturate)", diffuse);
  Require(light_direction_B.allFinite() && light_direction_B.norm() > 1e-9,
          "light_direction_B", "a finite non-zero vector, norm", light_direction_B.norm());
  Require(disc_segments >= 16, "disc_segments", "an integer >= 16", disc_segments);
}

double ShadeFace(const SceneAppearance& appearance, double albedo, const Vector3& n_B) {
  const double lambert = std::max(0.0, n_B.dot(appearance.light_direction_B.normalized()));
  return std::clamp(albedo * (appearance.ambient + appearance.diffuse * lambert), 0.0, 1.0);
}

std::vector<double> PlateSizes(const TargetSceneOptions& options) {
  std::vector<double> sizes;
  const SceneAppearance& look = options.appearance;
  for (size_t j = 0; j < options.target.labels.size(); ++j) {
    if (options.mode == MarkerMode::kDots) {
      sizes.push_back(look.plate_scale * options.target.dot_diameters[j]);
    } else {
      sizes.push_back(AprilTagQuadSize(options.tag_size) + 2.0 * look.tag_plate_margin);
    }
  }
  return sizes;
}

void CheckPlateClearance(const TargetSceneOptions& options) {
  const std::vector<double> sizes = PlateSizes(options);
  const Eigen::Matrix3Xd& points = options.target.points_O;
  const double clearance = options.appearance.min_clearance;
  for (int i = 0; i < points.cols(); ++i) {
    for (int j = i + 1; j < points.cols(); ++j) {
      const double dx = std::abs(points(0, i) - points(0, j));
      const double dy = std::abs(points(1, i) - points(1, j));
      const double needed = 0.5 * (sizes[i] + sizes[j]) + clearance;
      if (std::max(dx, dy) >= needed) continue;
      std::ostringstream message;
      message << "target: the plates of features " << options.target.labels[i] << " and "
              << options.target.labels[j] << " would overlap in the render ("
              << MarkerModeName(options.mode) << " mode): their centres are "
              << Millimetres(std::hypot(dx, dy)) << " apart in the target's xy-plane (|dx| "
              << Millimetres(dx) << ", |dy| " << Millimetres(dy) << "), but plates of "
              << Millimetres(sizes[i]) << " and " << Millimetres(sizes[j]) << " need |dx| or "
              << "|dy| >= " << Millimetres(needed) << " (half their sizes plus the "
              << Millimetres(clearance) << " clearance); use smaller "
              << (options.mode == MarkerMode::kDots ? "dots (dot_diameter)" : "tags (tag_size)")
              << " or move the features apart";
      throw std::invalid_argument(message.str());
    }
  }
}

RenderScene BuildTargetScene(const TargetSceneOptions& options) {
  const SceneAppearance& look = options.appearance;
  look.Validate();
  const TargetConfig& target = options.target;
  const int p = static_cast<int>(target.labels.size());
  if (target.points_O.cols() != p || static_cast<int>(target.dot_diameters.size()) != p) {
    throw std::invalid_argument("BuildTargetScene: expected labels, points_O and "
                                "dot_diameters of one size, received " + std::to_string(p) +
                                ", " + std::to_string(target.points_O.cols()) + ", " +
                                std::to_string(target.dot_diameters.size()));
  }
  if (!std::isfinite(options.table_height)) {
    throw std::invalid_argument("BuildTargetScene: table_height: expected a finite height (m)");
  }
  if (options.mode == MarkerMode::kChessboard) return BuildChessboardScene(options);
  if (options.mode == MarkerMode::kAprilTag && !(options.tag_size > 0.0)) {
    throw std::invalid_argument("BuildTargetScene: tag_size: expected a size > 0 m, received " +
                                std::to_string(options.tag_size));
  }
  const Matrix3 R_BO = options.X_BO.linear();
  const Vector3 x = R_BO.col(0), y = R_BO.col(1), n = R_BO.col(2);
  if (n.z() < kMinUprightness) {
    std::ostringstream message;
    message << "BuildTargetScene: X_BO: expected z_O within 60 deg of vertical (z_O . z_B >= "
            << kMinUprightness << ": posts hold the plates from below), received z_O . z_B = "
            << n.z();
    throw std::invalid_argument(message.str());
  }
  CheckPlateClearance(options);
  const std::vector<double> sizes = PlateSizes(options);

  RenderScene scene;
  scene.background_gray = ShadeFace(look, look.table_gray, Vector3::UnitZ());
  if (look.table_texture_contrast > 0.0) {
    scene.textures.push_back(TableTexture(look));
    const Vector3 c(options.X_BO.translation().x(), options.X_BO.translation().y(),
                    options.table_height);
    const double h = kTableHalfSize;
    const double repeats = 2.0 * h / look.table_texture_period;
    TexturedQuad table;
    table.corners_W = {c + Vector3(-h, -h, 0), c + Vector3(h, -h, 0), c + Vector3(h, h, 0),
                       c + Vector3(-h, h, 0)};
    table.tex_coords = {Eigen::Vector2d(0, 0), Eigen::Vector2d(repeats, 0),
                        Eigen::Vector2d(repeats, repeats), Eigen::Vector2d(0, repeats)};
    table.texture = 0;
    table.gray_scale = ShadeFace(look, 1.0, Vector3::UnitZ());
    scene.quads.push_back(table);
  }

  for (int j = 0; j < p; ++j) {
    const Vector3 p_B = options.X_BO * Vector3(target.points_O.col(j));
    // The slab's lowest point: its bottom face's corner furthest down.
    const double h = 0.5 * sizes[j];
    const double lowest = p_B.z() - (kPlateBelowMarker + look.plate_thickness) * n.z() -
                          h * (std::abs(x.z()) + std::abs(y.z()));
    if (lowest <= options.table_height) {
      std::ostringstream message;
      message << "BuildTargetScene: feature " << target.labels[j]
              << "'s plate would reach into the table: its lowest point is at z_B = "
              << lowest << " m, the table top at " << options.table_height
              << " m; raise X_BO or lower table_height";
      throw std::invalid_argument(message.str());
    }
    AddPostAndPlate(options, p_B, sizes[j], x, y, n, &scene);
    if (options.mode == MarkerMode::kDots) {
      AddDot(look, p_B, target.dot_diameters[j], x, y, n, &scene);
    } else {
      AddTag(options, target.labels[j], p_B, x, y, n, &scene);
    }
  }
  return scene;
}

}  // namespace pbvs
