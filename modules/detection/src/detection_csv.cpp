#include "voxcap/detection/detection_csv.h"

#include <fstream>

#include "voxcap/core/error.h"

namespace voxcap {

const char* extremityKindName(ExtremityKind kind) {
  switch (kind) {
    case ExtremityKind::Head:
      return "head";
    case ExtremityKind::Hand:
      return "hand";
    case ExtremityKind::Foot:
      return "foot";
  }
  return "unknown";
}

void writeDetectionCsv(const BodyDetection& detection, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write " + path);
  out << "kind,x,y,z,tip_x,tip_y,tip_z,geodesic\n";
  auto row = [&](const char* kind, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double g) {
    out << kind << ',' << a.x() << ',' << a.y() << ',' << a.z() << ',' << b.x() << ',' << b.y()
        << ',' << b.z() << ',' << g << '\n';
  };
  for (const Extremity& e : detection.extremities)
    row(extremityKindName(e.kind), e.joint, e.tip, e.geodesic);
  if (detection.ok) row("core", detection.core, detection.up, 0.0);
  if (!out) throw Error("cannot write " + path);
}

}  // namespace voxcap
