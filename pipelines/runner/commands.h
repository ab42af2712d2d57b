#pragma once
// The `voxcap` sub-commands. Each returns the process exit code; errors are thrown as voxcap::Error
// and printed by main().

#include <functional>
#include <string>
#include <vector>

#include "voxcap/joint_map/joint_regressor.h"

namespace voxcap::cli {

// "<what>: done/total frames" on stderr, every 10 frames, when it is a terminal and not `quiet`.
std::function<void(int done, int total)> terminalProgress(const std::string& what, bool quiet);

struct RunArgs {
  std::string pipeline, dataset, out, frames;
  std::vector<std::string> overrides;
  bool quiet = false;
  bool overlays = false;
  bool resume = false;  // every frame's overlay as PNG and a video per camera
  double smooth = 0.0;  // > 0: also write joints_smooth.csv, low-passed at this many Hz
  bool smooth_online = false;
  int threads = 1;  // for the fit's hypotheses (core/parallel.h); 0: one per core
};
int runCommand(const RunArgs& args);

int stagesCommand();
int validateCommand(const std::string& pipeline, const std::vector<std::string>& overrides);

struct SynthArgs {
  std::string motion = "builtin:combo", body = "procedural", rig = "he4", noise = "clean", out,
              body_assets, scene = "plain", image_format = "png";
  int frames = 300;
  unsigned seed = 1;
  double fps = 0;
  bool images = false, quiet = false;
};

struct EvalArgs {
  std::string truth, estimate, out;
};
int evalCommand(const EvalArgs& args);

struct MasksArgs {
  std::string truth, estimate, out;
};
int masksCommand(const MasksArgs& args);

struct SmoothArgs {
  std::string in, out;
  double cutoff = 6.0, fps = 60.0;
  bool online = false;
};
int smoothCommand(const SmoothArgs& args);

struct OffsetsArgs {
  std::vector<std::string> truth, estimate;  // paired in order
  std::string out;                           // empty: standard output
  // Non-empty: fit the offsets that follow the pose (joint_regressor.h) instead, on estimates that
  // already carry the fixed ones, and write them here.
  std::string regressor;
  double ridge = kRegressorRidge;
  std::vector<std::string> joints;  // the joints the regressor moves (empty: all)
  // One label per --truth file (a clip's name): each file is also scored with a regressor
  // learned on the other labels' files only (leave one group out).
  std::vector<std::string> groups;
};
int offsetsCommand(const OffsetsArgs& args);

struct ArmPriorArgs {
  std::vector<std::string> joints;  // joints.csv files of real motion
  std::string out;
  double spacing = 0.05;
};
int armPriorCommand(const ArmPriorArgs& args);

int synthCommand(const struct SynthArgs& args);

struct ImportArgs {
  std::string out, frames, image_format = "png", silhouettes = "static";
  double threshold = 30.0;
  bool quiet = false;
  // import video
  std::string rig;
  std::vector<std::string> videos, offsets, backgrounds;  // CAMERA=VALUE
  // import humaneva
  std::string subject_dir, sequence, background_sequence;
  std::vector<std::string> cameras;
  int first_image_index = 1;
};
int importVideoCommand(const ImportArgs& args);
int importHumanEvaCommand(const ImportArgs& args);

struct RigArgs {
  std::string format, in, out, volume, image_size;
  double fps = 0;  // import: the format carries none
};
int rigImportCommand(const RigArgs& args);

struct BatchArgs {
  std::string manifest, out;
  int jobs = 1;
  bool resume = false, quiet = false;
  std::vector<int> takes;  // --take: only these (a Slurm array task); no summary then
  bool summary_only = false, list = false;
};
// Exit 0 when every take finished ok, 3 when some failed or did not finish.
int batchCommand(const BatchArgs& args);
int rigExportCommand(const RigArgs& args);

struct CalibrateArgs {
  std::string images, out, rig, intrinsics, pattern = "9x6", board = "chessboard",
                                            dictionary = "DICT_5X5_100";
  double square = 0.1, marker = 0, fps = 60.0, tolerance = 1.0;
  bool free_k3 = false;
  int views = 30;
  unsigned seed = 1;
};
int calibrateCommand(const CalibrateArgs& args);
int calibrateCheckCommand(const CalibrateArgs& args);
int calibrateSynthCommand(const CalibrateArgs& args);
int calibrateBoardCommand(const CalibrateArgs& args);

}  // namespace voxcap::cli
