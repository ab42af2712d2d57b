#include "voxcap/joint_map/joint_offsets_stage.h"

#include <sstream>

namespace voxcap {

void JointOffsetsStage::declareOptions(Options& options) {
  options.add("apply", "move the joints (false: pass the poses through unchanged)", &apply_, true);
  for (int k = 0; k < kNumJoints; ++k) {
    const std::string name = jointName(static_cast<Joint>(k));
    options.add(name,
                "the " + name +
                    "'s offset: along, left and forward in its frame, in torso lengths "
                    "(joint_offsets.h)",
                &text_[k], std::string("0 0 0"));
  }
}

JointOffsets JointOffsetsStage::parse() const {
  JointOffsets out;
  for (int k = 0; k < kNumJoints; ++k) {
    std::istringstream in(text_[k]);
    Eigen::Vector3d& o = out.offset[k];
    std::string rest;
    if (!(in >> o.x() >> o.y() >> o.z()) || (in >> rest) || !o.allFinite())
      throw optionError(jointName(static_cast<Joint>(k)),
                        "must be three numbers (along left forward), got '" + text_[k] + "'");
  }
  return out;
}

void JointOffsetsStage::checkOptions() const { parse(); }

void JointOffsetsStage::prepare(const StageContext&) { offsets_ = parse(); }

Payload JointOffsetsStage::run(const Payload& input, FrameContext&) {
  PosePayload out = std::get<PosePayload>(input);
  if (apply_ && !out.pose.empty()) out.pose = applyJointOffsets(out.pose, offsets_);
  return out;
}

}  // namespace voxcap
