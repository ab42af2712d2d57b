#pragma once
// A detection written for inspection (the init and track stages' dumps): one CSV row per
// extremity, then the torso's core and axis, in world metres.

#include <string>

#include "voxcap/detection/extremities.h"

namespace voxcap {

const char* extremityKindName(ExtremityKind kind);

// Columns: kind,x,y,z,tip_x,tip_y,tip_z,geodesic. The extremities' rows hold the joint and the
// tip; a "core" row holds the core and, in the tip's columns, the unit axis towards the head.
// Throws voxcap::Error naming the file when it cannot be written.
void writeDetectionCsv(const BodyDetection& detection, const std::string& path);

}  // namespace voxcap
