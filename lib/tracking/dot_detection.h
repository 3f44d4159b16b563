#pragma once
// The dot front-end's detection steps, free of ViSP so they can be tested on their own: a
// global threshold, dark connected components, and labelling by area rank. Coordinates here
// are in the pixel-centre convention (pixel (i, j) at (i, j)); see feature_tracker.h.

#include <string>
#include <vector>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

// Half-open pixel rectangle [u_begin, u_end) x [v_begin, v_end).
struct PixelRect {
  int u_begin = 0;
  int v_begin = 0;
  int u_end = 0;
  int v_end = 0;
  bool empty() const { return u_end <= u_begin || v_end <= v_begin; }
};

// The whole image, and `rect` clipped to it.
PixelRect ImageRect(const GrayImage& image);
PixelRect ClipToImage(const PixelRect& rect, const GrayImage& image);

// An 8-connected region of pixels <= threshold.
struct DarkBlob {
  int area = 0;                        // pixels
  Vector2 centroid = Vector2::Zero();  // pixels, mean of the pixel centres
  // Inclusive bounding box (pixels).
  int u_min = 0, u_max = 0, v_min = 0, v_max = 0;
  bool touches_border = false;  // reaches the edge of the searched rectangle

  int bbox_width() const { return u_max - u_min + 1; }
  int bbox_height() const { return v_max - v_min + 1; }
  double fill_ratio() const;    // area / bounding-box area
  double aspect_ratio() const;  // long bbox side / short one, >= 1
};

// Otsu's threshold of the histogram of the image's pixels <= max_level: the gray level t
// maximising the between-class variance of {<= t} and {> t}. Returns 0 if those pixels have
// a single level.
int OtsuThreshold(const GrayImage& image, int max_level = 255);

// The dark blobs inside `roi` (clipped to the image) with min_area <= area <= max_area, in
// raster order of their first pixel.
std::vector<DarkBlob> FindDarkBlobs(const GrayImage& image, const PixelRect& roi, int threshold,
                                    double min_area, double max_area);

struct AreaRankLabelling {
  bool ok = false;
  std::vector<int> labels;      // labels[i] is the label of areas[i] (if ok)
  double min_area_ratio = 0.0;  // smallest ratio of consecutive sorted areas
  std::string refusal;          // why nothing was labelled (if !ok)
};

// Gives the blob with the k-th smallest area the label with the k-th smallest diameter.
// Refuses if areas.size() != labels.size() or some consecutive area ratio is below
// min_area_ratio. `labels` and `diameters` are parallel; the diameters must be distinct.
AreaRankLabelling LabelByAreaRank(const std::vector<double>& areas, const std::vector<int>& labels,
                                  const std::vector<double>& diameters, double min_area_ratio);

}  // namespace pbvs
