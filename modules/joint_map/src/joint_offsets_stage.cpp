#include "voxcap/joint_map/joint_offsets_stage.h"

#include <filesystem>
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
  options.add("regressor",
              "a CSV of offsets that follow the pose (joint_regressor.h, written by voxcap offsets "
              "--regressor), relative to the pipeline file, applied after the fixed offsets; "
              "empty: none",
              &regressor_path_, std::string());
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

void JointOffsetsStage::prepare(const StageContext& context) {
  offsets_ = parse();
  regressor_.reset();
  if (regressor_path_.empty()) return;
  const std::filesystem::path path = std::filesystem::path(context.pipeline_dir) / regressor_path_;
  try {
    regressor_ = JointRegressor::read(path.string());
  } catch (const Error& e) {
    throw optionError("regressor", e.what());
  }
}

Payload JointOffsetsStage::run(const Payload& input, FrameContext&) {
  PosePayload out = std::get<PosePayload>(input);
  if (!apply_ || out.pose.empty()) return out;
  out.pose = applyJointOffsets(out.pose, offsets_);
  if (regressor_) out.pose = regressor_->apply(out.pose);
  return out;
}

}  // namespace voxcap
