#include "voxcap/batch/take_record.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <nlohmann/json.hpp>

#include "voxcap/io/atomic_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace voxcap {
namespace {

std::optional<json> readJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

// Rows of joints.csv with at least one joint.
int posedRows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  int n = 0;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma != std::string::npos && line.find_first_not_of(",\r", comma) != std::string::npos)
      ++n;
  }
  return n;
}

}  // namespace

std::string takeFolder(const std::string& out_dir, const Take& take) {
  return (fs::path(out_dir) / "takes" / take.name).string();
}

TakeRecord readTakeRecord(const std::string& out_dir, const Take& take) {
  TakeRecord r;
  const fs::path dir = takeFolder(out_dir, take);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return r;
  const std::optional<json> state = readJson(dir / "take.json");
  r.state = "running";
  if (state) {
    r.state = state->value("state", "running");
    r.exit_code = state->value("exit_code", -1);
    r.error = state->value("error", "");
    r.seconds = state->value("seconds", -1.0);
    r.attempts = state->value("attempts", 0);
  }
  if (const std::optional<json> run = readJson(dir / "run.json")) {
    try {
      r.frames = run->at("frames").at("end").get<int>() - run->at("frames").at("first").get<int>();
      r.fps = run->value("fps_end_to_end", -1.0);
    } catch (const json::exception&) {
    }
  }
  if (fs::exists(dir / "joints.csv", ec)) r.posed = posedRows(dir / "joints.csv");
  if (const std::optional<json> eval = readJson(dir / "eval" / "eval.json")) {
    const auto mean = eval->find("mean_mm"), median = eval->find("median_mm");
    if (mean != eval->end() && mean->is_number()) r.mean_mm = mean->get<double>();
    if (median != eval->end() && median->is_number()) r.median_mm = median->get<double>();
  }
  return r;
}

void writeTakeState(const std::string& out_dir, const Take& take, const TakeRecord& record) {
  const json j = {{"name", take.name},
                  {"dataset", take.dataset},
                  {"pipeline", take.pipeline},
                  {"overrides", take.overrides},
                  {"frames", take.frames},
                  {"state", record.state},
                  {"exit_code", record.exit_code},
                  {"error", record.error},
                  {"seconds", record.seconds},
                  {"attempts", record.attempts}};
  writeTextFile((fs::path(takeFolder(out_dir, take)) / "take.json").string(), j.dump(2) + "\n");
}

std::string noFrameError(const std::string& take_dir) {
  const std::optional<json> run = readJson(fs::path(take_dir) / "run.json");
  if (!run) return "";
  try {
    const json& frames = run->at("frames");
    const int total = frames.at("total").get<int>();
    if (total == 0 || frames.at("ok").get<int>() != 0) return "";
    std::string first;
    if (run->contains("failures") && !(*run)["failures"].empty())
      first = " (first: " + (*run)["failures"][0].get<std::string>() + ")";
    return "no frame of " + std::to_string(total) + " could be processed" + first;
  } catch (const json::exception&) {
    return "";
  }
}

std::string errorFromLog(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.rfind("voxcap: error: ", 0) == 0) last = line.substr(15);
    if (line.rfind("voxcap: internal error: ", 0) == 0) last = line.substr(8);
  }
  return last;
}

}  // namespace voxcap
