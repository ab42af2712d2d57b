#pragma once
// joints.csv of the dataset spec: `frame` then `<joint>_x,_y,_z` columns (metres, world frame) in
// any order; an empty cell means "not available" for that frame and joint.

#include <fstream>
#include <string>
#include <vector>

#include "voxcap/core/skeleton.h"

namespace voxcap {

struct PoseRow {
  int frame = 0;
  Skeleton pose;  // joints not given in the file are invalid
};

// Throws voxcap::Error with the file, line and column for anything malformed.
std::vector<PoseRow> readJointsCsv(const std::string& path);
// Parse from text (the file name is used in messages only).
std::vector<PoseRow> parseJointsCsv(const std::string& text, const std::string& name);

// The canonical header line (joints in the spec's order), without a trailing newline.
std::string jointsCsvHeader();
// One row, without a trailing newline: empty cells for invalid joints.
std::string jointsCsvRow(int frame, const Skeleton& pose);

// Streams rows to a file as frames complete, flushing each, so a killed run keeps every finished
// frame. Rows go to <path>.partial and the file is renamed to <path> by close().
class JointsCsvWriter {
 public:
  explicit JointsCsvWriter(const std::string& path);
  ~JointsCsvWriter();
  void write(int frame, const Skeleton& pose);
  void close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_;
  std::ofstream out_;
};

}  // namespace voxcap
