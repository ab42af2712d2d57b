#include "builtin_stages.h"

#include "voxcap/silhouette/load_stage.h"

namespace voxcap {

const StageRegistry& builtinStages() {
  static const StageRegistry registry = [] {
    StageRegistry r;
    r.add<SilhouetteLoadStage>("silhouette.load", "the dataset's silhouette masks (frame set -> silhouette set)");
    return r;
  }();
  return registry;
}

}  // namespace voxcap
