#pragma once
// What the offscreen renderer draws: flat-shaded triangle meshes and textured quads in one
// world frame W, each with its final grey level (lighting is the scene builder's job, so the
// renderer stays unlit and every face is uniform). Free of GL, so scenes can be built and
// checked without a context.

#include <array>
#include <cstdint>
#include <vector>

#include "geometry/pose.h"

namespace pbvs {

// 8-bit grey texture, row-major, row 0 at the top (texture coordinate t = 0).
struct GrayTexture {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // width * height
  // Nearest-texel sampling keeps AprilTag cells crisp; linear suits smooth textures.
  bool nearest = true;
  // Texture coordinates outside [0, 1] repeat the texture (else they clamp to the edge).
  bool repeat = false;
};

// Triangles with one grey level: vertices_W holds 3 vertices per triangle.
struct FlatMesh {
  std::vector<Vector3> vertices_W;  // m
  double gray = 0.5;                // [0, 1]
};

// A planar quad with a texture, modulated by `gray_scale` (the face's lighting factor).
// Corner i has texture coordinate tex_coords[i] (s right, t down the texture's rows).
struct TexturedQuad {
  std::array<Vector3, 4> corners_W = {Vector3::Zero(), Vector3::Zero(), Vector3::Zero(),
                                      Vector3::Zero()};  // m, in order around the quad
  std::array<Eigen::Vector2d, 4> tex_coords = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0),
                                               Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)};
  int texture = 0;  // index into RenderScene::textures
  double gray_scale = 1.0;  // [0, 1]
};

struct RenderScene {
  double background_gray = 0.0;  // [0, 1], wherever no geometry is
  std::vector<FlatMesh> meshes;
  std::vector<GrayTexture> textures;
  std::vector<TexturedQuad> quads;
};

// Grey image in floating point grey levels ([0, 255] after rendering), row-major with pixel
// (u, v) at pixels[v * width + u] (image frame I: u right, v down, pixel centres at integer
// coordinates). The renderer's output, before the sensor model quantises it.
struct FloatImage {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;
  float at(int u, int v) const { return pixels[static_cast<size_t>(v) * width + u]; }
};

}  // namespace pbvs
