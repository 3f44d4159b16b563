#include "sim/camera/offscreen_renderer.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "image_test_support.h"

namespace pbvs {
namespace {

using test::FindDarkBlobs;
using test::NearestBlob;

// A black disc of `diameter` centred on p_C, facing the camera (in the plane Z = const, whose
// perspective image is an exact circle about the projected centre).
FlatMesh FrontalDisc(const Vector3& p_C, double diameter) {
  FlatMesh mesh;
  mesh.gray = 0.0;
  const int n = 128;
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    const double r = 0.5 * diameter;
    mesh.vertices_W.push_back(p_C);
    mesh.vertices_W.push_back(p_C + Vector3(r * std::cos(a0), r * std::sin(a0), 0));
    mesh.vertices_W.push_back(p_C + Vector3(r * std::cos(a1), r * std::sin(a1), 0));
  }
  return mesh;
}

// The rendered intensity centroid of a small dot lands on PinholeCamera::Project: the GL
// projection, the v-down row order and the pixel convention all agree with lib/camera and
// the bus. 3 mm dots at 0.2 .. 0.3 m are 8 .. 12 px across, at random sub-pixel positions
// over the whole image, 150 per setting.
TEST(OffscreenRendererTest, DotCentroidsLandOnThePinholeProjection) {
  const CameraIntrinsics k = test::OddIntrinsics();
  const PinholeCamera camera(k);
  for (int supersampling : {1, 3}) {
    OffscreenRendererOptions options;
    options.supersampling = supersampling;
    OffscreenRenderer renderer(k, options);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Vector2 bias = Vector2::Zero();
    double worst = 0.0;
    int count = 0;
    for (int repeat = 0; repeat < 5; ++repeat) {
      RenderScene scene;
      scene.background_gray = 1.0;
      std::vector<Vector3> points;
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 5; ++j) {
          const Vector2 uv(40.0 + 100.0 * i + unit(rng), 40.0 + 90.0 * j + unit(rng));
          points.push_back(camera.Ray(uv) * (0.2 + 0.1 * unit(rng)));
          scene.meshes.push_back(FrontalDisc(points.back(), 0.003));
        }
      }
      renderer.SetScene(scene);
      // The camera frame is the world frame here.
      const FloatImage image = renderer.Render(Pose::Identity());
      ASSERT_EQ(image.width, k.width);
      ASSERT_EQ(image.height, k.height);
      const std::vector<test::Blob> blobs = FindDarkBlobs(image, 128.0f, 255.0f, 0.0f);
      ASSERT_EQ(blobs.size(), points.size());
      for (const Vector3& p_C : points) {
        const Vector2 uv = camera.Project(p_C);
        const test::Blob* blob = NearestBlob(blobs, uv);
        ASSERT_NE(blob, nullptr);
        const Vector2 error = blob->centroid - uv;
        bias += error;
        ++count;
        worst = std::max(worst, error.norm());
        if (supersampling == 3) {
          EXPECT_LT(error.norm(), 0.05) << "dot at " << uv.transpose() << ", centroid "
                                        << blob->centroid.transpose();
        } else {
          EXPECT_LT(error.norm(), 0.3) << "dot at " << uv.transpose();
        }
        // Area: the disc's projected area, to the rasterisation's resolution.
        const double radius_px = 0.5 * 0.003 * std::sqrt(k.px * k.py) / p_C.z();
        const double area = M_PI * radius_px * radius_px;
        EXPECT_NEAR(blob->area, area, (supersampling == 3 ? 0.02 : 0.12) * area);
      }
    }
    bias /= count;
    // No systematic offset: a half-pixel slip in the conventions would show as ~0.5 px here
    // and a half-sub-pixel one as 0.5 / supersampling; the bounds are ~3 standard errors.
    EXPECT_LT(bias.norm(), supersampling == 3 ? 0.006 : 0.03) << "supersampling " << supersampling;
    std::printf("supersampling %d: worst dot centroid error %.4f px, mean (%.4f, %.4f) px\n",
                supersampling, worst, bias.x(), bias.y());
  }
}

TEST(OffscreenRendererTest, NearerSurfacesHideFartherOnes) {
  const CameraIntrinsics k = test::OddIntrinsics();
  OffscreenRenderer renderer(k);
  RenderScene scene;
  scene.background_gray = 1.0;
  FlatMesh far_square, near_square;
  far_square.gray = 0.2;
  near_square.gray = 0.6;
  const auto square = [](double z, double half, FlatMesh* mesh) {
    mesh->vertices_W = {Vector3(-half, -half, z), Vector3(half, -half, z),
                        Vector3(half, half, z),   Vector3(-half, -half, z),
                        Vector3(half, half, z),   Vector3(-half, half, z)};
  };
  square(0.5, 0.05, &far_square);
  square(0.4, 0.01, &near_square);
  // Drawn far-last, so only the depth test can put the near square in front.
  scene.meshes = {near_square, far_square};
  renderer.SetScene(scene);
  const FloatImage image = renderer.Render(Pose::Identity());
  const int u0 = static_cast<int>(std::lround(k.u0)), v0 = static_cast<int>(std::lround(k.v0));
  EXPECT_NEAR(image.at(u0, v0), 0.6f * 255.0f, 0.51f);
  EXPECT_NEAR(image.at(u0 + 30, v0), 0.2f * 255.0f, 0.51f);
  EXPECT_NEAR(image.at(5, 5), 255.0f, 0.01f);
}

TEST(OffscreenRendererTest, TexturesAppearTheRightWayRound) {
  // A 2 x 2 texture: dark top-left texel. Its quad spans the view with t = 0 at the top
  // (small v) and s = 0 on the left (small u).
  const CameraIntrinsics k = test::OddIntrinsics();
  OffscreenRenderer renderer(k);
  RenderScene scene;
  GrayTexture texture;
  texture.width = 2;
  texture.height = 2;
  texture.pixels = {10, 200, 200, 200};
  scene.textures.push_back(texture);
  TexturedQuad quad;
  const double h = 0.2;
  quad.corners_W = {Vector3(-h, -h, 0.5), Vector3(h, -h, 0.5), Vector3(h, h, 0.5),
                    Vector3(-h, h, 0.5)};  // C: -y is up in the image
  quad.tex_coords = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1),
                     Eigen::Vector2d(0, 1)};
  scene.quads.push_back(quad);
  renderer.SetScene(scene);
  const FloatImage image = renderer.Render(Pose::Identity());
  EXPECT_NEAR(image.at(250, 150), 10.0f, 0.51f);   // top-left quarter
  EXPECT_NEAR(image.at(400, 150), 200.0f, 0.51f);  // top-right
  EXPECT_NEAR(image.at(250, 300), 200.0f, 0.51f);  // bottom-left
}

TEST(OffscreenRendererTest, RejectsMalformedScenesAndOptions) {
  const CameraIntrinsics k = test::OddIntrinsics();
  OffscreenRendererOptions bad;
  bad.supersampling = 0;
  EXPECT_THROW(OffscreenRenderer(k, bad), std::invalid_argument);
  OffscreenRenderer renderer(k);
  RenderScene scene;
  scene.background_gray = 1.5;
  EXPECT_THROW(renderer.SetScene(scene), std::invalid_argument);
  scene.background_gray = 0.5;
  FlatMesh mesh;
  mesh.vertices_W = {Vector3::Zero(), Vector3::UnitX()};
  scene.meshes = {mesh};
  EXPECT_THROW(renderer.SetScene(scene), std::invalid_argument);
  scene.meshes.clear();
  TexturedQuad quad;
  quad.texture = 0;  // no textures
  scene.quads = {quad};
  EXPECT_THROW(renderer.SetScene(scene), std::invalid_argument);
}

TEST(BoxDownsampleTest, AveragesBlocks) {
  const std::vector<uint8_t> input = {0, 3, 6, 9, 0, 0,  //
                                      3, 6, 9, 0, 0, 0};
  const FloatImage out = BoxDownsample(input.data(), 6, 2, 2);
  ASSERT_EQ(out.width, 3);
  ASSERT_EQ(out.height, 1);
  EXPECT_FLOAT_EQ(out.pixels[0], 3.0f);
  EXPECT_FLOAT_EQ(out.pixels[1], 6.0f);
  EXPECT_FLOAT_EQ(out.pixels[2], 0.0f);
  EXPECT_THROW(BoxDownsample(input.data(), 6, 2, 4), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
