#include "tracking/dot_tracker.h"

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "tracking/dot_detection.h"
#include "tracking/subpixel_centroid.h"

namespace pbvs {
namespace {

// Re-centring passes of the sub-pixel refinement: the second removes most of the bias of a
// window centred on the thresholded centroid; more change nothing measurable.
constexpr int kRefineIterations = 2;
// A freshly initialised vpDot2 must find the blob it was seeded with (pixels).
constexpr double kInitMaxOffsetPx = 1.0;
// Refinement window: at least this margin beyond the dot's ellipse (pixels), then a ring this
// wide for the background level (pixels).
constexpr double kMinRefineMarginPx = 1.5;
constexpr double kRefineRingWidthPx = 1.5;

[[noreturn]] void ThrowOption(const std::string& name, const std::string& expected,
                              double received) {
  std::ostringstream message;
  message << "DotTrackerOptions." << name << ": expected " << expected << ", received " << received;
  throw std::invalid_argument(message.str());
}

std::string Format(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Inclusive pixel box.
struct Box {
  int u_min = 0, v_min = 0, u_max = -1, v_max = -1;
  bool Intersects(const Box& other) const {
    return u_min <= other.u_max && other.u_min <= u_max && v_min <= other.v_max &&
           other.v_min <= v_max;
  }
  double half_extent() const { return 0.5 * std::max(u_max - u_min + 1, v_max - v_min + 1); }
};

// One configured label and its track. Positions in the pixel-centre convention.
struct DotSlot {
  int label = 0;
  double diameter = 0.0;  // m
  bool tracking = false;
  bool found_last_frame = false;
  bool found_before = false;
  vpDot2 dot;
  Vector2 centre = Vector2::Zero();  // refined centre, pixels
  double area = 0.0;                 // vpDot2 area at the last success, pixels
  int threshold = 0;                 // gray level: dark is <= threshold
  Box box;
};

// Where a track must land: the prediction window, or within max_motion of the seed.
struct SearchLimit {
  Vector2 seed = Vector2::Zero();
  Vector2 half_size = Vector2::Zero();  // > 0 for a window
  double max_distance = 0.0;            // > 0 without a window
};

}  // namespace

void DotTrackerOptions::Validate() const {
  if (threshold < -1 || threshold > 254) {
    ThrowOption("threshold", "-1 (automatic) or a gray level in [0, 254]", threshold);
  }
  if (!(area_ratio_threshold > 1.0)) {
    ThrowOption("area_ratio_threshold", "a ratio > 1", area_ratio_threshold);
  }
  if (!(min_area_px > 0.0)) ThrowOption("min_area_px", "an area > 0 pixels", min_area_px);
  if (!(max_area_px > min_area_px)) {
    ThrowOption("max_area_px", "an area > min_area_px", max_area_px);
  }
  if (!(min_fill_ratio >= 0.0 && min_fill_ratio <= 1.0)) {
    ThrowOption("min_fill_ratio", "a ratio in [0, 1]", min_fill_ratio);
  }
  if (!(max_aspect_ratio >= 1.0)) {
    ThrowOption("max_aspect_ratio", "a ratio >= 1", max_aspect_ratio);
  }
  if (!(max_area_change > 1.0 && max_area_change < area_ratio_threshold)) {
    ThrowOption("max_area_change",
                "a ratio in (1, area_ratio_threshold = " + Format(area_ratio_threshold) + ")",
                max_area_change);
  }
  if (!(max_motion_px > 0.0)) ThrowOption("max_motion_px", "a distance > 0 pixels", max_motion_px);
  if (!(default_window_half_size_px > 0.0)) {
    ThrowOption("default_window_half_size_px", "a size > 0 pixels", default_window_half_size_px);
  }
  if (border_margin_px < 0)
    ThrowOption("border_margin_px", "a margin >= 0 pixels", border_margin_px);
  if (!(refine_margin_px >= 1.5)) {
    ThrowOption("refine_margin_px", "a margin >= 1.5 pixels", refine_margin_px);
  }
  if (!(min_contrast > 0.0 && min_contrast < 255.0)) {
    ThrowOption("min_contrast", "a contrast in (0, 255) gray levels", min_contrast);
  }
  if (!(ellipsoid_shape_precision >= 0.0 && ellipsoid_shape_precision <= 1.0)) {
    ThrowOption("ellipsoid_shape_precision", "a precision in [0, 1]", ellipsoid_shape_precision);
  }
  if (!(ellipsoid_bad_points_fraction >= 0.0 && ellipsoid_bad_points_fraction <= 1.0)) {
    ThrowOption("ellipsoid_bad_points_fraction", "a fraction in [0, 1]",
                ellipsoid_bad_points_fraction);
  }
  if (!(size_precision >= 0.0 && size_precision <= 1.0)) {
    ThrowOption("size_precision", "a precision in [0, 1]", size_precision);
  }
}

struct DotTracker::Impl {
  DotTrackerOptions options;
  std::vector<int> labels;     // ascending
  std::vector<int> labels_in;  // as configured, parallel to diameters
  std::vector<double> diameters;
  std::vector<DotSlot> slots;  // parallel to labels
  TrackerCounters counters;
  std::string last_refusal;
  vpImage<unsigned char> I;
  int width = 0;
  int height = 0;

  void ConfigureDot(vpDot2& dot) const {
    dot = vpDot2();
    dot.setGraphics(false);
    // Moments are needed by vpDot2's ellipse-shape test.
    dot.setComputeMoments(true);
    dot.setEllipsoidShapePrecision(options.ellipsoid_shape_precision);
    dot.setEllipsoidBadPointsPercentage(options.ellipsoid_bad_points_fraction);
    dot.setSizePrecision(options.size_precision);
  }

  void CopyToVisp(const GrayImage& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
      std::ostringstream message;
      message << "DotTracker::Track: expected a " << image.width << " x " << image.height
              << " image with " << static_cast<int64_t>(image.width) * image.height
              << " pixels, received " << image.pixels.size();
      throw std::invalid_argument(message.str());
    }
    if (image.width != width || image.height != height) {
      // A new image size invalidates every track.
      for (DotSlot& slot : slots) slot.tracking = false;
      width = image.width;
      height = image.height;
      I.resize(static_cast<unsigned int>(height), static_cast<unsigned int>(width));
    }
    std::memcpy(I.bitmap, image.pixels.data(), image.pixels.size());
  }

  Box BoxOf(const vpDot2& dot) const {
    const vpRect rect = dot.getBBox();
    Box box;
    box.u_min = static_cast<int>(std::lround(rect.getLeft()));
    box.v_min = static_cast<int>(std::lround(rect.getTop()));
    box.u_max = static_cast<int>(std::lround(rect.getRight()));
    box.v_max = static_cast<int>(std::lround(rect.getBottom()));
    return box;
  }

  bool ClearOfBorder(const Box& box) const {
    const int m = options.border_margin_px;
    return box.u_min >= m && box.v_min >= m && box.u_max <= width - 1 - m &&
           box.v_max <= height - 1 - m;
  }

  // Checks the track `slot.dot` just produced and, if it passes, measures its sub-pixel centre
  // and stores it, its area, box and next threshold in the slot (else leaves the slot as it
  // was).
  bool Accept(const GrayImage& image, DotSlot& slot, const SearchLimit& limit) {
    const vpImagePoint cog = slot.dot.getCog();
    const Vector2 centre(cog.get_u(), cog.get_v());
    const double area = slot.dot.getArea();
    if (!(area > 0.0)) return false;
    if (slot.area > 0.0) {
      const double ratio = area / slot.area;
      if (ratio > options.max_area_change || ratio < 1.0 / options.max_area_change) return false;
    }
    const Box box = BoxOf(slot.dot);
    if (!ClearOfBorder(box)) return false;
    const Vector2 offset = centre - limit.seed;
    if (limit.max_distance > 0.0) {
      if (offset.norm() > limit.max_distance) return false;
    } else if (std::abs(offset.x()) > limit.half_size.x() ||
               std::abs(offset.y()) > limit.half_size.y()) {
      return false;
    }

    Vector2 refined = centre;
    double threshold = slot.threshold;
    if (options.subpixel_refinement) {
      const vpColVector nij = slot.dot.get_nij();  // mu20, mu11, mu02 over m00 (pixels^2)
      DotWindow window;
      window.moments << nij[0], nij[1], nij[1], nij[2];
      // The blurred edge is about a pixel wide; beyond ~0.3 semi-axes the dot's surround may
      // end (the camera sim's plates are 0.25 diameters wider than their dots).
      const double radius = std::sqrt(area / M_PI);
      window.margin = std::clamp(0.3 * radius, kMinRefineMarginPx, options.refine_margin_px);
      window.ring_width = kRefineRingWidthPx;
      const double reach = box.half_extent() + window.margin + window.ring_width;
      const Box extent{static_cast<int>(std::floor(centre.x() - reach)),
                       static_cast<int>(std::floor(centre.y() - reach)),
                       static_cast<int>(std::ceil(centre.x() + reach)),
                       static_cast<int>(std::ceil(centre.y() + reach))};
      bool crowded = false;
      for (const DotSlot& other : slots) {
        if (&other != &slot && other.tracking && other.box.Intersects(extent)) crowded = true;
      }
      // A neighbour inside the window would pull the weighted centroid, so the thresholded
      // centre is kept instead.
      if (!crowded) {
        const DotCentroid fine =
            RefineDarkDotCentroid(image, centre, window, kRefineIterations, options.min_contrast);
        if (!fine.ok) return false;
        refined = fine.centroid;
        // Midway between the dot and its surround: the threshold least sensitive to blur
        // and noise, updated so that slow lighting changes are followed.
        threshold = 0.5 * (fine.background + slot.dot.getMeanGrayLevel());
      }
    }
    slot.centre = refined;
    slot.area = area;
    slot.box = box;
    slot.threshold = std::clamp(static_cast<int>(std::lround(threshold)), 0, 254);
    return true;
  }

  bool TrackSlot(const GrayImage& image, DotSlot& slot, const ImageFeature* predicted) {
    SearchLimit limit;
    if (predicted != nullptr) {
      limit.seed = predicted->uv - Vector2::Constant(kPixelCentreOffset);
      limit.half_size = WindowOf(*predicted);
    } else {
      limit.seed = slot.centre;
      limit.max_distance = options.max_motion_px;
    }
    // On failure the vpDot2 is left as it is: a lost slot is restarted from a fresh one.
    slot.dot.setCog(vpImagePoint(limit.seed.y(), limit.seed.x()));
    slot.dot.setGrayLevelMin(0);
    slot.dot.setGrayLevelMax(static_cast<unsigned int>(slot.threshold));
    try {
      // The window must not grow: a grown window may hand over a neighbour dot.
      slot.dot.track(I, false);
    } catch (const vpException&) {
      return false;
    }
    return Accept(image, slot, limit);
  }

  Vector2 WindowOf(const ImageFeature& predicted) const {
    Vector2 half = predicted.window_half_size;
    if (!(half.x() > 0.0)) half.x() = options.default_window_half_size_px;
    if (!(half.y() > 0.0)) half.y() = options.default_window_half_size_px;
    return half;
  }

  bool ShapeOk(const DarkBlob& blob) const {
    return blob.fill_ratio() >= options.min_fill_ratio &&
           blob.aspect_ratio() <= options.max_aspect_ratio;
  }

  bool OverlapsTracked(const DarkBlob& blob, const DotSlot* except) const {
    const Box box{blob.u_min, blob.v_min, blob.u_max, blob.v_max};
    for (const DotSlot& slot : slots) {
      if (&slot != except && slot.tracking && slot.box.Intersects(box)) return true;
    }
    return false;
  }

  // Starts `slot` on `blob`; false (and the slot untouched) if vpDot2 or the checks refuse.
  bool StartOn(const GrayImage& image, DotSlot& slot, const DarkBlob& blob, int threshold,
               double reference_area, const SearchLimit& limit) {
    DotSlot trial = slot;
    ConfigureDot(trial.dot);
    trial.threshold = threshold;
    trial.area = reference_area;
    try {
      trial.dot.initTracking(I, vpImagePoint(blob.centroid.y(), blob.centroid.x()), 0,
                             static_cast<unsigned int>(threshold));
    } catch (const vpException&) {
      return false;
    }
    const vpImagePoint cog = trial.dot.getCog();
    if ((Vector2(cog.get_u(), cog.get_v()) - blob.centroid).norm() > kInitMaxOffsetPx) {
      return false;
    }
    if (!Accept(image, trial, limit)) return false;
    trial.tracking = true;
    slot = trial;
    return true;
  }

  // A lost label with a prediction: the one dot in its window that looks like it did.
  bool SearchWindow(const GrayImage& image, DotSlot& slot, const ImageFeature& predicted) {
    // Without a remembered area there is nothing to tell the dot from its neighbours, so
    // only a full detection may label it.
    if (!(slot.area > 0.0)) return false;
    SearchLimit limit;
    limit.seed = predicted.uv - Vector2::Constant(kPixelCentreOffset);
    limit.half_size = WindowOf(predicted);
    // The window bounds the dot's centre, so the blob search reaches one dot size (as last
    // seen, plus a margin for growth) beyond it.
    const double reach = 1.5 * slot.box.half_extent() + 2.0;
    PixelRect roi;
    roi.u_begin = static_cast<int>(std::floor(limit.seed.x() - limit.half_size.x() - reach));
    roi.v_begin = static_cast<int>(std::floor(limit.seed.y() - limit.half_size.y() - reach));
    roi.u_end = static_cast<int>(std::ceil(limit.seed.x() + limit.half_size.x() + reach)) + 1;
    roi.v_end = static_cast<int>(std::ceil(limit.seed.y() + limit.half_size.y() + reach)) + 1;
    const std::vector<DarkBlob> blobs =
        FindDarkBlobs(image, roi, slot.threshold, options.min_area_px, options.max_area_px);
    DotSlot accepted;
    int matches = 0;
    for (const DarkBlob& blob : blobs) {
      // A blob cut by the search area may be a larger one outside it.
      if (blob.touches_border || !ShapeOk(blob) || OverlapsTracked(blob, &slot)) continue;
      const Vector2 offset = blob.centroid - limit.seed;
      if (std::abs(offset.x()) > limit.half_size.x() ||
          std::abs(offset.y()) > limit.half_size.y()) {
        continue;
      }
      DotSlot trial = slot;
      trial.tracking = false;
      if (StartOn(image, trial, blob, slot.threshold, slot.area, limit)) {
        accepted = trial;
        ++matches;
      }
    }
    // Two look-alikes in the window: either could be the dot.
    if (matches != 1) return false;
    slot = accepted;
    return true;
  }

  // The dark blobs that may be dots at `threshold`, and their labelling by area.
  AreaRankLabelling LabelAt(const GrayImage& image, int threshold,
                            std::vector<DarkBlob>* blobs) const {
    blobs->clear();
    for (const DarkBlob& blob : FindDarkBlobs(image, ImageRect(image), threshold,
                                              options.min_area_px, options.max_area_px)) {
      const Box box{blob.u_min, blob.v_min, blob.u_max, blob.v_max};
      if (!blob.touches_border && ClearOfBorder(box) && ShapeOk(blob)) blobs->push_back(blob);
    }
    std::vector<double> areas;
    for (const DarkBlob& blob : *blobs) areas.push_back(blob.area);
    AreaRankLabelling labelling =
        LabelByAreaRank(areas, labels_in, diameters, options.area_ratio_threshold);
    if (!labelling.ok) labelling.refusal += " (threshold " + std::to_string(threshold) + ")";
    return labelling;
  }

  // Detection thresholds to try, in order. Automatic: Otsu's threshold of the image, which
  // splits dots from a light plate; then Otsu's threshold of its dark class, for a scene in
  // which a mid-grey background (the camera sim's table) falls in the dark class with the
  // dots and, fragmented by the plates, breaks the count.
  std::vector<int> DetectionThresholds(const GrayImage& image) const {
    if (options.threshold >= 0) return {options.threshold};
    const int first = OtsuThreshold(image);
    std::vector<int> thresholds = {first};
    const int second = OtsuThreshold(image, first);
    if (second > 0 && second < first - options.min_contrast) thresholds.push_back(second);
    return thresholds;
  }

  void Detect(const GrayImage& image) {
    ++counters.detections;
    std::vector<DarkBlob> blobs;
    AreaRankLabelling labelling;
    int threshold = 0;
    std::string refusals;
    for (const int candidate : DetectionThresholds(image)) {
      threshold = candidate;
      labelling = LabelAt(image, threshold, &blobs);
      if (labelling.ok) break;
      refusals += (refusals.empty() ? "" : "; ") + labelling.refusal;
    }
    if (!labelling.ok) {
      ++counters.detection_refusals;
      last_refusal = "detection refused: " + refusals;
      return;
    }
    // Every tracked dot must sit on the blob detection gave its label; otherwise one of the
    // two is wrong and neither can be trusted.
    std::vector<const DarkBlob*> blob_of(slots.size(), nullptr);
    for (size_t i = 0; i < blobs.size(); ++i) {
      const size_t s =
          std::lower_bound(labels.begin(), labels.end(), labelling.labels[i]) - labels.begin();
      blob_of[s] = &blobs[i];
    }
    for (size_t s = 0; s < slots.size(); ++s) {
      if (!slots[s].tracking) continue;
      const DarkBlob& blob = *blob_of[s];
      const Vector2& c = slots[s].centre;
      if (c.x() < blob.u_min || c.x() > blob.u_max || c.y() < blob.v_min || c.y() > blob.v_max) {
        ++counters.label_conflicts;
        last_refusal = "detection gave label " + std::to_string(slots[s].label) +
                       " to another dot than the one tracked; all labels dropped";
        for (DotSlot& slot : slots) slot.tracking = false;
        return;
      }
    }
    last_refusal.clear();
    for (size_t s = 0; s < slots.size(); ++s) {
      if (slots[s].tracking) continue;
      const DarkBlob& blob = *blob_of[s];
      SearchLimit limit;
      limit.seed = blob.centroid;
      limit.max_distance = kInitMaxOffsetPx;
      StartOn(image, slots[s], blob, threshold, 0.0, limit);
    }
  }
};

DotTracker::DotTracker(const std::vector<int>& labels, const std::vector<double>& dot_diameters,
                       const DotTrackerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Validate();
  if (labels.size() != dot_diameters.size()) {
    throw std::invalid_argument("DotTracker: expected one dot diameter per label (" +
                                std::to_string(labels.size()) + "), received " +
                                std::to_string(dot_diameters.size()));
  }
  impl_->options = options;
  impl_->labels = SortedUniqueLabels(labels);
  impl_->labels_in = labels;
  impl_->diameters = dot_diameters;
  // Labelling by area rank can only work if the dots' areas (diameter squared) differ by more
  // than the ratio demanded of the measured areas.
  std::vector<size_t> order(labels.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return dot_diameters[a] < dot_diameters[b]; });
  for (size_t k = 0; k < order.size(); ++k) {
    const double d = dot_diameters[order[k]];
    if (!(d > 0.0)) {
      throw std::invalid_argument("DotTracker: expected dot diameters > 0 m, received " +
                                  std::to_string(d) + " for label " +
                                  std::to_string(labels[order[k]]));
    }
    if (k == 0) continue;
    const double previous = dot_diameters[order[k - 1]];
    const double area_ratio = (d / previous) * (d / previous);
    if (area_ratio < options.area_ratio_threshold) {
      std::ostringstream message;
      message << "DotTracker: labels " << labels[order[k - 1]] << " and " << labels[order[k]]
              << " have dot diameters " << previous << " m and " << d
              << " m; labelling by area needs an area ratio >= area_ratio_threshold = "
              << options.area_ratio_threshold << ", received " << area_ratio;
      throw std::invalid_argument(message.str());
    }
  }
  for (const int label : impl_->labels) {
    DotSlot slot;
    slot.label = label;
    slot.diameter = dot_diameters[std::find(labels.begin(), labels.end(), label) - labels.begin()];
    impl_->ConfigureDot(slot.dot);
    impl_->slots.push_back(slot);
  }
}

DotTracker::~DotTracker() = default;

std::vector<ImageFeature> DotTracker::Track(const GrayImage& image,
                                            const FeatureFrame* prediction) {
  Impl& m = *impl_;
  m.CopyToVisp(image);
  ++m.counters.frames;

  std::vector<const ImageFeature*> predicted(m.slots.size(), nullptr);
  if (prediction != nullptr) {
    for (size_t s = 0; s < m.slots.size(); ++s) {
      const ImageFeature* feature = FindFeature(*prediction, m.slots[s].label);
      if (feature != nullptr && feature->found && feature->uv.allFinite()) predicted[s] = feature;
    }
  }

  // 1. Frame-to-frame tracking.
  for (size_t s = 0; s < m.slots.size(); ++s) {
    DotSlot& slot = m.slots[s];
    if (slot.tracking) slot.tracking = m.TrackSlot(image, slot, predicted[s]);
  }
  // 2. Two tracks on one dot: one of them jumped to a neighbour, and which is unknown.
  for (size_t a = 0; a < m.slots.size(); ++a) {
    for (size_t b = a + 1; b < m.slots.size(); ++b) {
      DotSlot& first = m.slots[a];
      DotSlot& second = m.slots[b];
      if (!first.tracking || !second.tracking) continue;
      const double radius = std::min(first.box.half_extent(), second.box.half_extent());
      if ((first.centre - second.centre).norm() < radius || first.box.Intersects(second.box)) {
        first.tracking = false;
        second.tracking = false;
      }
    }
  }
  // 3. Lost labels with a prediction: search their windows.
  for (size_t s = 0; s < m.slots.size(); ++s) {
    if (!m.slots[s].tracking && predicted[s] != nullptr) {
      m.SearchWindow(image, m.slots[s], *predicted[s]);
    }
  }
  // 4. Still missing: detect and label the whole image.
  const bool any_missing = std::any_of(m.slots.begin(), m.slots.end(),
                                       [](const DotSlot& slot) { return !slot.tracking; });
  if (any_missing) m.Detect(image);

  std::vector<ImageFeature> features;
  features.reserve(m.slots.size());
  for (DotSlot& slot : m.slots) {
    ImageFeature feature;
    feature.label = slot.label;
    feature.found = slot.tracking;
    if (slot.tracking) {
      feature.uv = slot.centre + Vector2::Constant(kPixelCentreOffset);
      ++m.counters.features_found;
      if (!slot.found_last_frame && slot.found_before) ++m.counters.relabelled;
      slot.found_before = true;
    } else if (slot.found_last_frame) {
      ++m.counters.lost;
    }
    slot.found_last_frame = slot.tracking;
    features.push_back(feature);
  }
  return features;
}

void DotTracker::Reset() {
  for (DotSlot& slot : impl_->slots) {
    slot.tracking = false;
    slot.area = 0.0;
  }
}

const std::vector<int>& DotTracker::labels() const { return impl_->labels; }
const TrackerCounters& DotTracker::counters() const { return impl_->counters; }
const DotTrackerOptions& DotTracker::options() const { return impl_->options; }
std::string DotTracker::diagnostics() const { return impl_->last_refusal; }

}  // namespace pbvs
