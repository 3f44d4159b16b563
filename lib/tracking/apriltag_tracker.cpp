#include "tracking/apriltag_tracker.h"

#include <visp3/core/vpImage.h>
#include <visp3/detection/vpDetectorAprilTag.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

// tag36h11 encodes IDs 0 .. 586.
constexpr int kTag36h11IdCount = 587;
// Pixels; ViSP's bundled AprilTag detector returns corners with the origin at the corner of
// the top-left pixel, not at its centre as the rest of ViSP and the bus: this moves them to
// pixel-centre coordinates. Measured by the tests on rendered tags (an axis-aligned tag at
// integer pixels has exact corners).
constexpr double kDetectorCornerOffset = -0.5;

[[noreturn]] void ThrowOption(const std::string& name, const std::string& expected,
                              double received) {
  std::ostringstream message;
  message << "AprilTagTrackerOptions." << name << ": expected " << expected << ", received "
          << received;
  throw std::invalid_argument(message.str());
}

Vector2 ToVector(const vpImagePoint& point) { return Vector2(point.get_u(), point.get_v()); }

double Cross(const Vector2& a, const Vector2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

void AprilTagTrackerOptions::Validate() const {
  if (!(quad_decimate >= 1.0 && quad_decimate <= 8.0)) {
    ThrowOption("quad_decimate", "a factor in [1, 8]", quad_decimate);
  }
  if (!(quad_sigma >= 0.0 && quad_sigma <= 10.0)) {
    ThrowOption("quad_sigma", "a blur in [0, 10] pixels", quad_sigma);
  }
  if (num_threads < 1 || num_threads > 64) {
    ThrowOption("num_threads", "a thread count in [1, 64]", num_threads);
  }
  if (!(decode_sharpening >= 0.0 && decode_sharpening <= 1.0)) {
    ThrowOption("decode_sharpening", "a factor in [0, 1]", decode_sharpening);
  }
}

bool QuadDiagonalIntersection(const Vector2& corner0, const Vector2& corner1,
                              const Vector2& corner2, const Vector2& corner3, Vector2* centre) {
  // corner0 + s (corner2 - corner0) = corner1 + t (corner3 - corner1), solved for s.
  const Vector2 d0 = corner2 - corner0;
  const Vector2 d1 = corner3 - corner1;
  const double denominator = Cross(d0, d1);
  if (std::abs(denominator) <= 1e-9 * d0.norm() * d1.norm()) return false;
  const double s = Cross(corner1 - corner0, d1) / denominator;
  *centre = corner0 + s * d0;
  return true;
}

struct AprilTagTracker::Impl {
  AprilTagTrackerOptions options;
  std::vector<int> labels;
  TrackerCounters counters;
  std::vector<bool> found_last_frame;
  std::vector<bool> found_before;
  std::string diagnostics;
  vpDetectorAprilTag detector{vpDetectorAprilTag::TAG_36h11};
  vpImage<unsigned char> I;
};

AprilTagTracker::AprilTagTracker(const std::vector<int>& labels,
                                 const AprilTagTrackerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Validate();
  impl_->labels = SortedUniqueLabels(labels);
  for (const int label : impl_->labels) {
    if (label < 0 || label >= kTag36h11IdCount) {
      throw std::invalid_argument("AprilTagTracker: expected labels that are tag36h11 IDs in [0, " +
                                  std::to_string(kTag36h11IdCount - 1) + "], received " +
                                  std::to_string(label));
    }
  }
  impl_->options = options;
  vpDetectorAprilTag& detector = impl_->detector;
  detector.setAprilTagQuadDecimate(static_cast<float>(options.quad_decimate));
  detector.setAprilTagQuadSigma(static_cast<float>(options.quad_sigma));
  detector.setAprilTagNbThreads(options.num_threads);
  detector.setAprilTagRefineEdges(options.refine_edges);
  detector.setAprilTagDecodeSharpening(options.decode_sharpening);
  detector.setDisplayTag(false);
  impl_->found_last_frame.assign(impl_->labels.size(), false);
  impl_->found_before.assign(impl_->labels.size(), false);
}

AprilTagTracker::~AprilTagTracker() = default;

std::vector<ImageFeature> AprilTagTracker::Track(const GrayImage& image,
                                                 const FeatureFrame* /*prediction*/) {
  Impl& m = *impl_;
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
    std::ostringstream message;
    message << "AprilTagTracker::Track: expected a " << image.width << " x " << image.height
            << " image with " << static_cast<int64_t>(image.width) * image.height
            << " pixels, received " << image.pixels.size();
    throw std::invalid_argument(message.str());
  }
  if (static_cast<int>(m.I.getWidth()) != image.width ||
      static_cast<int>(m.I.getHeight()) != image.height) {
    m.I.resize(static_cast<unsigned int>(image.height), static_cast<unsigned int>(image.width));
  }
  std::memcpy(m.I.bitmap, image.pixels.data(), image.pixels.size());
  ++m.counters.frames;
  ++m.counters.detections;

  m.detector.detect(m.I);
  const std::vector<int> ids = m.detector.getTagsId();
  std::vector<std::vector<vpImagePoint>>& polygons = m.detector.getPolygon();
  m.diagnostics.clear();

  std::vector<ImageFeature> features;
  features.reserve(m.labels.size());
  for (size_t s = 0; s < m.labels.size(); ++s) {
    ImageFeature feature;
    feature.label = m.labels[s];
    const int count = static_cast<int>(std::count(ids.begin(), ids.end(), feature.label));
    if (count > 1) {
      m.diagnostics = "tag " + std::to_string(feature.label) + " seen " + std::to_string(count) +
                      " times; not reported";
    }
    if (count == 1) {
      const size_t i = std::find(ids.begin(), ids.end(), feature.label) - ids.begin();
      Vector2 centre = ToVector(m.detector.getCog(i));
      const std::vector<vpImagePoint>& corners = polygons[i];
      if (m.options.centre == TagCentreMethod::kDiagonals && corners.size() == 4) {
        Vector2 intersection;
        if (QuadDiagonalIntersection(ToVector(corners[0]), ToVector(corners[1]),
                                     ToVector(corners[2]), ToVector(corners[3]), &intersection)) {
          centre = intersection;
        }
      }
      feature.uv = centre + Vector2::Constant(kDetectorCornerOffset + kPixelCentreOffset);
      feature.found = feature.uv.allFinite();
    }
    if (feature.found) {
      ++m.counters.features_found;
      if (!m.found_last_frame[s] && m.found_before[s]) ++m.counters.relabelled;
      m.found_before[s] = true;
    } else if (m.found_last_frame[s]) {
      ++m.counters.lost;
    }
    m.found_last_frame[s] = feature.found;
    features.push_back(feature);
  }
  return features;
}

void AprilTagTracker::Reset() {}

const std::vector<int>& AprilTagTracker::labels() const { return impl_->labels; }
const TrackerCounters& AprilTagTracker::counters() const { return impl_->counters; }
std::string AprilTagTracker::diagnostics() const { return impl_->diagnostics; }

}  // namespace pbvs
