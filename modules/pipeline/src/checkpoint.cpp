#include "voxcap/pipeline/checkpoint.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "voxcap/core/error.h"
#include "voxcap/core/state_codec.h"
#include "voxcap/io/atomic_file.h"

namespace voxcap {
namespace {

// The layout of the stages' saved states; a checkpoint of another version is refused.
constexpr int kCheckpointVersion = 3;

void putBlock(std::ostringstream& out, const std::string& name, const std::string& text) {
  out << name << ' ' << text.size() << '\n' << text << '\n';
}

std::string getBlock(std::istream& in, const std::string& name, const std::string& path) {
  std::string key;
  std::size_t size = 0;
  if (!(in >> key >> size) || key != name)
    throw fileError(path, "malformed checkpoint: expected '" + name + "'");
  in.get();  // the newline after the size
  std::string text(size, '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size)))
    throw fileError(path, "checkpoint cut short in '" + name + "'");
  return text;
}

}  // namespace

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  std::ostringstream out;
  out << "voxcap-checkpoint " << kCheckpointVersion << "\nfirst " << c.first << "\nend " << c.end
      << "\nlast " << c.last_frame << '\n';
  putBlock(out, "dataset", c.dataset);
  putBlock(out, "pipeline", c.pipeline);
  out << "states " << c.states.size() << '\n';
  for (const std::string& s : c.states) putBlock(out, "state", s);
  writeTextFile(path, out.str());
}

std::optional<Checkpoint> readCheckpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, "cannot be read");
  Checkpoint c;
  std::string magic, key;
  int version = 0;
  std::size_t states = 0;
  if (!(in >> magic >> version) || magic != "voxcap-checkpoint" || version != kCheckpointVersion)
    throw fileError(path, "is not a voxcap checkpoint of this version (" +
                              std::to_string(kCheckpointVersion) + "): run again without --resume");
  if (!(in >> key >> c.first) || key != "first" || !(in >> key >> c.end) || key != "end" ||
      !(in >> key >> c.last_frame) || key != "last")
    throw fileError(path, "malformed checkpoint header");
  c.dataset = getBlock(in, "dataset", path);
  c.pipeline = getBlock(in, "pipeline", path);
  if (!(in >> key >> states) || key != "states")
    throw fileError(path, "malformed checkpoint: expected 'states'");
  for (std::size_t i = 0; i < states; ++i) c.states.push_back(getBlock(in, "state", path));
  return c;
}

std::string frameRecordLine(const PoseRecord& r) {
  StateWriter w;
  w.integer(r.frame)
      .real(r.fitness)
      .flag(r.reinitialised)
      .skeleton(r.pose)
      .flag(r.model.has_value());
  if (r.model) w.model(*r.model);
  return w.str();
}

PoseRecord parseFrameRecord(const std::string& line) {
  StateReader in(line);
  PoseRecord r;
  r.frame = static_cast<int>(in.integer());
  r.fitness = in.real();
  r.reinitialised = in.flag();
  r.pose = in.skeleton();
  if (in.flag()) r.model = in.model();
  return r;
}

}  // namespace voxcap
