#pragma once
// Stages `voxels.classify` (sets voxel_class on every voxel) and `voxels.select` (keeps only the
// voxels of some classes), both labelled cloud -> labelled cloud.

#include "voxcap/pipeline/stage.h"
#include "voxcap/voxel_classes/voxel_classifier.h"

namespace voxcap {

class ClassifyStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::Cloud; }
  PayloadType outputType() const override { return PayloadType::Cloud; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  Payload run(const Payload& input, FrameContext& frame) override;

 private:
  int interior_depth_ = 2;
  std::string search_;
};

class SelectStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::Cloud; }
  PayloadType outputType() const override { return PayloadType::Cloud; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  Payload run(const Payload& input, FrameContext& frame) override;

 private:
  std::string classes_;
};

// "surface,middle" -> mask of classBit()s; throws voxcap::Error naming a bad class name.
unsigned parseClassList(const std::string& text);

}  // namespace voxcap
