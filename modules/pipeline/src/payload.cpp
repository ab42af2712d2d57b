#include "voxcap/pipeline/payload.h"

namespace voxcap {

const char* payloadTypeName(PayloadType t) {
  switch (t) {
    case PayloadType::FrameSet:
      return "frame set";
    case PayloadType::SilhouetteSet:
      return "silhouette set";
    case PayloadType::Cloud:
      return "labelled cloud";
    case PayloadType::Pose:
      return "pose";
  }
  return "?";
}

int SilhouetteSet::available() const {
  int n = 0;
  for (const cv::Mat& m : masks) n += !m.empty();
  return n;
}

bool SilhouetteSet::labelled() const {
  for (const cv::Mat& m : labels)
    if (!m.empty()) return true;
  return false;
}

PayloadType payloadType(const Payload& p) { return static_cast<PayloadType>(p.index()); }

int payloadFrame(const Payload& p) {
  return std::visit(
      [](const auto& v) -> int {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, FrameSet>)
          return v.frame();
        else
          return v.frame;
      },
      p);
}

}  // namespace voxcap
