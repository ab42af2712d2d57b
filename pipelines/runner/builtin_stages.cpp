#include "builtin_stages.h"

#include "voxcap/carving/sfs_stage.h"
#include "voxcap/exports/pose_sinks.h"
#include "voxcap/init/init_stage.h"
#include "voxcap/joint_map/joint_offsets_stage.h"
#include "voxcap/silhouette/extract_stage.h"
#include "voxcap/silhouette/load_stage.h"
#include "voxcap/tracking/track_stage.h"
#include "voxcap/report/stage_plot.h"
#include "voxcap/voxel_classes/classify_stage.h"

namespace voxcap {

const StageRegistry& builtinStages() {
  static const StageRegistry registry = [] {
    StageRegistry r;
    r.add<SilhouetteLoadStage>("silhouette.load",
                               "the dataset's silhouette masks (frame set -> silhouette set)");
    r.add<SilhouetteExtractStage>("silhouette.extract",
                                  "silhouettes from the colour frames by background subtraction "
                                  "(frame set -> silhouette set)");
    r.add<SfsStage>(
        "carve.sfs",
        "labelled shape-from-silhouette over a look-up table (silhouette set -> labelled cloud)");
    r.add<ClassifyStage>(
        "voxels.classify",
        "surface / middle / interior voxel classes by connectivity (cloud -> cloud)");
    r.add<SelectStage>("voxels.select", "keep only the voxels of some classes (cloud -> cloud)");
    r.add<InitStage>(
        "init.silhouette",
        "automatic initialisation from a segmented silhouette, paper Sec. 3 (cloud -> pose)");
    r.add<TrackStage>("track.hierarchical",
                      "hierarchical tracking: head, torso, limbs by constrained ICP, global fit; "
                      "paper Sec. 4 (pose -> pose)");
    r.add<JointOffsetsStage>("pose.joint_offsets",
                             "the body model's joints moved to a skeleton's joint centres by "
                             "learned offsets (pose -> pose)");
    return r;
  }();
  return registry;
}

RunSinks builtinSinks() {
  RunSinks sinks = poseFileSinks();
  sinks.push_back(stagePlotSink());
  return sinks;
}

}  // namespace voxcap
