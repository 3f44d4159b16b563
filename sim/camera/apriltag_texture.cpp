#include "sim/camera/apriltag_texture.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

namespace pbvs {
namespace {

struct FamilyDeleter {
  void operator()(apriltag_family_t* family) const { tag36h11_destroy(family); }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

// Debian's libapriltag exports apriltag_to_image but keeps image_u8_destroy in
// libapriltag-utils, which the sim does not link. The image is two calloc'd blocks (see
// image_u8_create_stride), so free() them the way image_u8_destroy does.
struct ImageDeleter {
  void operator()(image_u8_t* image) const {
    std::free(image->buf);
    std::free(image);
  }
};
using ImagePtr = std::unique_ptr<image_u8_t, ImageDeleter>;

FamilyPtr CreateFamily() {
  FamilyPtr family(tag36h11_create());
  if (family == nullptr) throw std::runtime_error("tag36h11_create failed");
  return family;
}

}  // namespace

int AprilTagBlackCells() { return CreateFamily()->width_at_border; }
int AprilTagTotalCells() { return CreateFamily()->total_width; }
int AprilTagFamilySize() { return static_cast<int>(CreateFamily()->ncodes); }

double AprilTagQuadSize(double tag_size) {
  const FamilyPtr family = CreateFamily();
  return tag_size * family->total_width / family->width_at_border;
}

GrayTexture AprilTagTexture(int id, uint8_t black, uint8_t white) {
  const FamilyPtr family = CreateFamily();
  if (id < 0 || id >= static_cast<int>(family->ncodes)) {
    throw std::invalid_argument("AprilTagTexture: expected a tag36h11 ID in [0, " +
                                std::to_string(family->ncodes) + "), received " +
                                std::to_string(id));
  }
  const ImagePtr image(apriltag_to_image(family.get(), id));
  if (image == nullptr) throw std::runtime_error("apriltag_to_image failed");
  GrayTexture texture;
  texture.width = static_cast<int>(image->width);
  texture.height = static_cast<int>(image->height);
  texture.nearest = true;
  texture.repeat = false;
  texture.pixels.resize(static_cast<size_t>(texture.width) * texture.height);
  for (int row = 0; row < texture.height; ++row) {
    for (int col = 0; col < texture.width; ++col) {
      const uint8_t value = image->buf[row * image->stride + col];
      texture.pixels[static_cast<size_t>(row) * texture.width + col] =
          value > 127 ? white : black;
    }
  }
  return texture;
}

}  // namespace pbvs
