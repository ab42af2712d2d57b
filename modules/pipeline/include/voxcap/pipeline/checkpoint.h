#pragma once
// What `voxcap run --resume` continues from: <out>/.voxcap-checkpoint, rewritten (atomically) after
// every frame with the last complete frame and every stage's state, and <out>/.voxcap-frames, one
// line per finished frame with its exact pose, fitness, re-initialisation flag and model
// (joints.csv rounds to micrometres; a resumed run must give the same numbers).

#include <optional>
#include <string>
#include <vector>

#include "voxcap/io/pose_track.h"

namespace voxcap {

struct Checkpoint {
  std::string pipeline;  // Pipeline::describe() of the run
  std::string dataset;   // dataset folder
  int first = 0, end = 0;
  int last_frame = -1;              // the last frame whose outputs are complete
  std::vector<std::string> states;  // per step, Stage::saveState()
};

void writeCheckpoint(const std::string& path, const Checkpoint& checkpoint);
// std::nullopt when there is no checkpoint; throws voxcap::Error naming the file when it is
// malformed.
std::optional<Checkpoint> readCheckpoint(const std::string& path);

// One line of .voxcap-frames (no newline), and its parse (throws voxcap::Error).
std::string frameRecordLine(const PoseRecord& record);
PoseRecord parseFrameRecord(const std::string& line);

}  // namespace voxcap
