#pragma once
// What a batch knows of one take: <out>/takes/<name>/take.json (written by the batch as the take
// starts and ends) and the figures read back from the take's own run outputs (run.json,
// joints.csv, eval/eval.json), for the summary.

#include <string>

#include "voxcap/batch/manifest.h"

namespace voxcap {

struct TakeRecord {
  std::string state = "pending";  // pending, running, ok, failed
  int exit_code = -1;             // of `voxcap run`; 128 + N when killed by signal N
  std::string error;              // the run's error message, or why the take failed
  double seconds = -1.0;          // wall time of the take's last attempt; < 0 when none
  int attempts = 0;               // runs started (a resumed take counts each)
  // From the run's outputs, when there are any.
  int frames = 0;         // the frame range the run covered
  int posed = 0;          // frames of joints.csv with a pose
  double fps = -1.0;      // end to end, of the last attempt; < 0 when none
  double mean_mm = -1.0;  // Eq. (7) against the dataset's truth; < 0 when none
  double median_mm = -1.0;
};

// <out_dir>/takes/<take.name>.
std::string takeFolder(const std::string& out_dir, const Take& take);

// The record of a take from its folder: take.json, then the run's outputs. A take with no folder
// is pending; a take.json that cannot be read counts as an interrupted ("running") take.
TakeRecord readTakeRecord(const std::string& out_dir, const Take& take);
// take.json, atomically.
void writeTakeState(const std::string& out_dir, const Take& take, const TakeRecord& record);

// Why a run that exited 0 still failed: it processed frames and got none through (its
// run.json; the first failure quoted). Empty otherwise.
std::string noFrameError(const std::string& take_dir);

// The last line of the take's log that reads "voxcap: error: ..." or "voxcap: internal error:
// ...", without the prefix; empty when none.
std::string errorFromLog(const std::string& log_path);

}  // namespace voxcap
