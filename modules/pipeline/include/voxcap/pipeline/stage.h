#pragma once
// A pipeline stage (PCL style): public non-virtual entry points check their inputs, then call one
// protected virtual that does the work. Stages are built by name from the StageRegistry.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/core/error.h"
#include "voxcap/pipeline/options.h"
#include "voxcap/pipeline/payload.h"

namespace voxcap {

// What a stage may know about the run before the first frame.
struct StageContext {
  Rig rig;
  std::string dataset_dir;
  std::string cache_dir;  // for tables computed once per rig (may be empty: no caching)
  // The pipeline file's folder: options that name a file (a prior) are read relative to it.
  // Empty for a pipeline parsed from text: relative to the working folder.
  std::string pipeline_dir;
};

// What a stage may read of the frame beyond its input: the frame's files, and the last payload of
// each type produced earlier in this frame (so init can use the silhouettes behind a cloud). A
// stage names the types it reads in Stage::reads(); the pipeline checks an earlier stage gives
// each.
struct FrameContext {
  explicit FrameContext(FrameSet frame_set) : frames(std::move(frame_set)) {}
  FrameSet frames;
  std::map<PayloadType, Payload> latest;
  bool has(PayloadType type) const { return latest.count(type) > 0; }
  // The latest payload of a type; throws voxcap::Error when no stage gave one this frame.
  const Payload& get(PayloadType type) const;
  const SilhouetteSet& silhouettes() const;
  const CloudPayload& cloud() const;
};

class Stage {
 public:
  virtual ~Stage() = default;

  const std::string& type() const { return type_; }
  virtual PayloadType inputType() const = 0;
  virtual PayloadType outputType() const = 0;
  // The payloads beyond its input that the stage reads from the FrameContext; Pipeline::parse
  // refuses a pipeline where no earlier stage gives one of them.
  virtual std::vector<PayloadType> reads() const { return {}; }

  Options& options() { return options_; }
  const Options& options() const { return options_; }

  // Validates the options (throws voxcap::Error naming the stage and option).
  void validate() const { checkOptions(); }
  // Whether the stage's work fits the rig (e.g. a grid over its volume), before any stage
  // prepares; throws voxcap::Error naming what to change.
  void checkFits(const StageContext& context) const { checkContext(context); }
  // Validates the options and the fit, then prepares for the rig.
  void initialize(const StageContext& context);
  // Reads ahead what process() will read of a later frame's FrameSet (its files), on another
  // thread while the runner processes this frame (--threads above 1). Touches only `frames`,
  // whose slots cache what it loads; the results are the same with it or without.
  void prefetch(const FrameSet& frames) const { prefetchInput(frames); }
  // Checks the input's type, then runs the stage on one frame.
  Payload process(const Payload& input, FrameContext& frame);

  // Where the stage may write its own extra dumps (debug images); empty when dumping is off. The
  // runner sets it to <out>/dumps/<stage> for steps with `dump: true`.
  void setDumpDir(std::string dir) { dump_dir_ = std::move(dir); }

  // The state a stage carries from frame to frame, as text (see core/state_codec.h), for
  // `voxcap run --resume`; empty for a stage without such state. Called between frames only;
  // restoreState gets what saveState gave, on a stage initialised with the same options and rig.
  virtual std::string saveState() const { return {}; }
  virtual void restoreState(const std::string& /*state*/) {}
  const std::string& dumpDir() const { return dump_dir_; }

 protected:
  // Called once after construction: declare options with options().add(...).
  virtual void declareOptions(Options& options) {}
  // Throw (via optionError) when an option value is out of range.
  virtual void checkOptions() const {}
  // Throw when the rig makes the stage's work too large (cheap: nothing allocated).
  virtual void checkContext(const StageContext& context) const {}
  virtual void prepare(const StageContext& context) {}
  // What prefetch() loads: nothing, unless the stage reads the dataset's files.
  virtual void prefetchInput(const FrameSet& frames) const {}
  virtual Payload run(const Payload& input, FrameContext& frame) = 0;

  Error optionError(const std::string& option, const std::string& problem) const;
  void requirePositive(const std::string& option, double value) const;
  void requireNonNegative(const std::string& option, double value) const;

 private:
  friend class StageRegistry;
  std::string type_;
  Options options_;
  std::string dump_dir_;
};

}  // namespace voxcap
