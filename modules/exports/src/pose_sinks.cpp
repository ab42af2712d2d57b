#include "voxcap/exports/pose_sinks.h"

#include "voxcap/exports/bvh_export.h"
#include "voxcap/exports/poses_json.h"
#include "voxcap/exports/trc_export.h"

namespace voxcap {
namespace {

class PoseFileSink : public RunSink {
 public:
  using Writer = void (*)(const std::string&, const PoseTrack&);
  PoseFileSink(std::string file, Writer write) : file_(std::move(file)), write_(write) {}
  std::string file() const override { return file_; }
  bool wants(const RunSummary& summary) const override { return !summary.joints_csv.empty(); }
  void write(const std::string& path, const RunSummary& summary) const override {
    write_(path, summary.poses);
  }

 private:
  std::string file_;
  Writer write_;
};

}  // namespace

RunSinks poseFileSinks() {
  return {std::make_shared<PoseFileSink>("poses.bvh", writeBvh),
          std::make_shared<PoseFileSink>("poses.trc", writeTrc),
          std::make_shared<PoseFileSink>("poses.json", writePosesJson)};
}

}  // namespace voxcap
