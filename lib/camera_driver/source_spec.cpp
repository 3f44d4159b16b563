#include "camera_driver/source_spec.h"

#include <stdexcept>

namespace pbvs {

const char* ToString(SourceKind kind) {
  switch (kind) {
    case SourceKind::kV4l2: return "v4l2";
    case SourceKind::kDc1394: return "dc1394";
    case SourceKind::kGStreamer: return "gstreamer";
    case SourceKind::kFile: return "file";
    case SourceKind::kFolder: return "folder";
  }
  return "unknown";
}

SourceSpec ParseSourceSpec(const std::string& text) {
  const std::string expected =
      "expected KIND:WHERE with KIND one of v4l2, dc1394, gstreamer, file, folder (e.g. "
      "v4l2:/dev/video0, folder:frames/)";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0) {
    throw std::invalid_argument("--source: " + expected + ", received '" + text + "'");
  }
  const std::string kind = text.substr(0, colon);
  SourceSpec spec;
  spec.where = text.substr(colon + 1);
  if (kind == "v4l2") {
    spec.kind = SourceKind::kV4l2;
  } else if (kind == "dc1394") {
    spec.kind = SourceKind::kDc1394;
  } else if (kind == "gstreamer") {
    spec.kind = SourceKind::kGStreamer;
  } else if (kind == "file") {
    spec.kind = SourceKind::kFile;
  } else if (kind == "folder") {
    spec.kind = SourceKind::kFolder;
  } else {
    throw std::invalid_argument("--source: " + expected + ", received the kind '" + kind + "'");
  }
  if (spec.where.empty()) {
    throw std::invalid_argument("--source: " + expected + ", received nothing after '" + kind +
                                ":'");
  }
  return spec;
}

}  // namespace pbvs
