#pragma once
// Stage `carve.sfs`: labelled shape-from-silhouette (silhouette set -> labelled cloud).

#include <memory>

#include "voxcap/carving/carver.h"
#include "voxcap/pipeline/stage.h"

namespace voxcap {

class SfsStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::SilhouetteSet; }
  PayloadType outputType() const override { return PayloadType::Cloud; }
  const LookupTable* table() const { return table_.get(); }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void checkContext(const StageContext& context) const override;
  void prepare(const StageContext& context) override;
  Payload run(const Payload& input, FrameContext& frame) override;

 private:
  double voxel_size_ = 0.02;
  int min_views_ = 0;
  bool cache_ = true;
  double max_table_gb_ = 4.0;
  std::unique_ptr<LookupTable> table_;
};

}  // namespace voxcap
