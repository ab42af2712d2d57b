#include "voxcap/io/joints_csv.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/number_text.h"

namespace voxcap {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  for (std::string& s : cells) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return cells;
}

}  // namespace

std::vector<PoseRow> parseJointsCsv(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto where = [&](int l) { return name + ":" + std::to_string(l); };

  // Header.
  do {
    if (!std::getline(in, line))
      throw fileError(name, "empty file, expected a header line starting with 'frame'");
    ++line_no;
  } while (line.find_first_not_of(" \t\r") == std::string::npos);
  const std::vector<std::string> header = splitCsv(line);
  int frame_col = -1;
  // column -> (joint, axis)
  std::vector<std::pair<int, int>> columns(header.size(), {-1, -1});
  std::vector<std::array<int, 3>> joint_cols(kNumJoints, {-1, -1, -1});
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (h == "frame") {
      frame_col = static_cast<int>(c);
      continue;
    }
    const auto us = h.rfind('_');
    const std::string stem = us == std::string::npos ? h : h.substr(0, us);
    const std::string axis = us == std::string::npos ? "" : h.substr(us + 1);
    const auto joint = jointFromName(stem);
    const int a = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
    if (!joint || a < 0)
      throw fileError(where(line_no),
                      "unknown column '" + h +
                          "' (expected frame or <joint>_x/_y/_z, joints: head, neck, pelvis, l_/r_ "
                          "shoulder, elbow, wrist, hip, knee, ankle)");
    if (joint_cols[idx(*joint)][a] >= 0)
      throw fileError(where(line_no), "column '" + h + "' appears twice");
    joint_cols[idx(*joint)][a] = static_cast<int>(c);
    columns[c] = {idx(*joint), a};
  }
  if (frame_col < 0) throw fileError(where(line_no), "header has no 'frame' column");
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& jc = joint_cols[j];
    const int n = (jc[0] >= 0) + (jc[1] >= 0) + (jc[2] >= 0);
    if (n != 0 && n != 3)
      throw fileError(where(line_no), std::string("joint '") + jointName(static_cast<Joint>(j)) +
                                          "' needs all of _x, _y, _z columns");
  }

  std::vector<PoseRow> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = splitCsv(line);
    if (cells.size() != header.size())
      throw fileError(where(line_no), "has " + std::to_string(cells.size()) +
                                          " cells, the header has " +
                                          std::to_string(header.size()));
    PoseRow row;
    double f = 0;
    if (!parseNumber(cells[frame_col], f) || !(f >= 0) || f != std::floor(f) || f > 1e9)
      throw fileError(where(line_no), "frame '" + cells[frame_col] +
                                          "' is not a non-negative integer (at most 10^9)");
    row.frame = static_cast<int>(f);
    if (!rows.empty() && row.frame <= rows.back().frame)
      throw fileError(where(line_no),
                      "frame " + std::to_string(row.frame) + " does not follow frame " +
                          std::to_string(rows.back().frame) + " (frames must increase)");
    for (int j = 0; j < kNumJoints; ++j) {
      const auto& jc = joint_cols[j];
      if (jc[0] < 0) continue;
      int empty = 0;
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) {
        const std::string& s = cells[jc[a]];
        if (s.empty()) {
          ++empty;
          continue;
        }
        if (!parseNumber(s, p[a]))
          throw fileError(where(line_no),
                          "column '" + header[jc[a]] + "': '" + s + "' is not a finite number");
      }
      if (empty == 3) continue;
      if (empty != 0)
        throw fileError(where(line_no), std::string("joint '") + jointName(static_cast<Joint>(j)) +
                                            "' has some coordinates empty and some not");
      row.pose.set(static_cast<Joint>(j), p);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<PoseRow> readJointsCsv(const std::string& path) {
  return parseJointsCsv(readTextFile(path), path);
}

std::string jointsCsvHeader() {
  std::string h = "frame";
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string n = jointName(static_cast<Joint>(j));
    h += "," + n + "_x," + n + "_y," + n + "_z";
  }
  return h;
}

std::string jointsCsvRow(int frame, const Skeleton& pose) {
  std::string row = std::to_string(frame);
  char buf[96];
  for (int j = 0; j < kNumJoints; ++j) {
    if (!pose.valid[j]) {
      row += ",,,";
      continue;
    }
    const Eigen::Vector3d& p = pose.position[j];
    std::snprintf(buf, sizeof(buf), ",%.6f,%.6f,%.6f", p.x(), p.y(), p.z());
    row += buf;
  }
  return row;
}

JointsCsvWriter::JointsCsvWriter(const std::string& path) : path_(path), temp_(path + ".partial") {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw fileError(path, "cannot be written");
  out_ << jointsCsvHeader() << '\n';
  out_.flush();
}

JointsCsvWriter::~JointsCsvWriter() {
  try {
    close();
  } catch (...) {
  }
}

void JointsCsvWriter::write(int frame, const Skeleton& pose) {
  out_ << jointsCsvRow(frame, pose) << '\n';
  out_.flush();
  if (!out_) throw fileError(path_, "write failed");
}

void JointsCsvWriter::close() {
  if (!out_.is_open()) return;
  out_.close();
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec) throw fileError(path_, "cannot be written: " + ec.message());
}

}  // namespace voxcap
