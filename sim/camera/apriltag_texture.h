#pragma once
// AprilTag tag36h11 bitmaps for the renderer, from the apriltag library itself
// (tag36h11_create, apriltag_to_image), so the rendered codes are the ones its detector --
// and ViSP's vpDetectorAprilTag, which wraps it -- decodes.

#include <cstdint>

#include "sim/camera/render_scene.h"

namespace pbvs {

// Cells across the black square (ViSP's and the detector's "tag size" spans these) and across
// the whole bitmap including its white border: 8 and 10 for tag36h11.
int AprilTagBlackCells();
int AprilTagTotalCells();
// Number of tag36h11 codes (587): valid IDs are [0, AprilTagFamilySize()).
int AprilTagFamilySize();

// Edge of the whole bitmap (white border included) for a tag whose black square has edge
// tag_size (m).
double AprilTagQuadSize(double tag_size);

// The tag36h11 bitmap of `id`, white border included, row 0 at the tag's top; black cells get
// `black`, white ones `white` (grey levels). Nearest-texel sampling, no repeat. Throws
// std::invalid_argument for an ID outside the family.
GrayTexture AprilTagTexture(int id, uint8_t black, uint8_t white);

}  // namespace pbvs
