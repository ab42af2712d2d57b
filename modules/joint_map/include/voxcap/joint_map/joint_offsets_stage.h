#pragma once
// Stage `pose.joint_offsets` (pose -> pose): moves each tracked joint from the body model's joint
// to the skeleton convention the offsets were learned for (joint_offsets.h). One option per joint,
// "along left forward" in torso lengths, as `voxcap offsets` prints them; then, with `regressor`,
// the offsets that follow the pose (joint_regressor.h).

#include <array>
#include <optional>
#include <string>

#include "voxcap/joint_map/joint_offsets.h"
#include "voxcap/joint_map/joint_regressor.h"
#include "voxcap/pipeline/stage.h"

namespace voxcap {

class JointOffsetsStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::Pose; }
  PayloadType outputType() const override { return PayloadType::Pose; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void prepare(const StageContext& context) override;
  Payload run(const Payload& input, FrameContext& frame) override;

 private:
  // The options' text parsed; throws voxcap::Error naming the option.
  JointOffsets parse() const;

  bool apply_ = true;
  std::array<std::string, kNumJoints> text_;
  JointOffsets offsets_;
  std::string regressor_path_;
  std::optional<JointRegressor> regressor_;
};

}  // namespace voxcap
