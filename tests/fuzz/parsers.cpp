#include "parsers.h"

#include "voxcap/batch/manifest.h"
#include "voxcap/core/error.h"
#include "voxcap/io/joints_csv.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/motion/bvh.h"
#include "voxcap/pipeline/pipeline.h"
#include "voxcap/pipeline/registry.h"

namespace voxcap::fuzz {
namespace {

template <typename F>
bool accepted(F&& parse) {
  try {
    parse();
    return true;
  } catch (const Error&) {
    return false;
  }
}

// Stages of every payload shape and option type, so the loader's type and option checks all run.
class Loader : public Stage {
 public:
  Loader(PayloadType in, PayloadType out) : in_(in), out_(out) {}
  PayloadType inputType() const override { return in_; }
  PayloadType outputType() const override { return out_; }

 protected:
  void declareOptions(Options& o) override {
    o.add("size", "a length", &size_, 0.02);
    o.add("count", "a count", &count_, 3);
    o.add("flag", "a switch", &flag_, false);
    o.add("name", "a word", &name_, std::string("x"));
  }
  void checkOptions() const override { requirePositive("size", size_); }
  Payload run(const Payload& in, FrameContext&) override { return in; }

 private:
  PayloadType in_, out_;
  double size_ = 0;
  int count_ = 0;
  bool flag_ = false;
  std::string name_;
};

const StageRegistry& registry() {
  static const StageRegistry r = [] {
    StageRegistry reg;
    reg.add("a.frames", "", [] {
      return std::make_unique<Loader>(PayloadType::FrameSet, PayloadType::SilhouetteSet);
    });
    reg.add("b.cloud", "", [] {
      return std::make_unique<Loader>(PayloadType::SilhouetteSet, PayloadType::Cloud);
    });
    reg.add("c.pose", "",
            [] { return std::make_unique<Loader>(PayloadType::Cloud, PayloadType::Pose); });
    return reg;
  }();
  return r;
}

}  // namespace

bool rigYaml(const std::string& data) {
  return accepted([&] { parseRig(data, "fuzz/rig.yaml"); });
}
bool bvh(const std::string& data) {
  return accepted([&] { parseBvh(data, "fuzz.bvh"); });
}
bool jointsCsv(const std::string& data) {
  return accepted([&] { parseJointsCsv(data, "fuzz/joints.csv"); });
}
bool pipelineYaml(const std::string& data) {
  return accepted(
      [&] { Pipeline::parse(data, "fuzz.yaml", registry(), {}).initialize(StageContext{}); });
}

bool manifest(const std::string& data) {
  const bool yaml = accepted([&] { parseManifest(data, "fuzz/manifest.yaml", "/base"); });
  const bool csv = accepted([&] { parseManifest(data, "fuzz/manifest.csv", "/base"); });
  return yaml || csv;
}

}  // namespace voxcap::fuzz
