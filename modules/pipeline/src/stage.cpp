#include "voxcap/pipeline/stage.h"

#include <cstdio>

namespace voxcap {

const Payload& FrameContext::get(PayloadType type) const {
  const auto it = latest.find(type);
  if (it == latest.end())
    throw Error(std::string("no ") + payloadTypeName(type) +
                " for this frame: no earlier stage gave one");
  return it->second;
}

const SilhouetteSet& FrameContext::silhouettes() const {
  return std::get<SilhouetteSet>(get(PayloadType::SilhouetteSet));
}

const CloudPayload& FrameContext::cloud() const {
  return std::get<CloudPayload>(get(PayloadType::Cloud));
}

void Stage::initialize(const StageContext& context) {
  checkOptions();
  checkContext(context);
  prepare(context);
}

Payload Stage::process(const Payload& input, FrameContext& frame) {
  if (payloadType(input) != inputType())
    throw Error("stage '" + type_ + "' takes a " + payloadTypeName(inputType()) + ", got a " +
                payloadTypeName(payloadType(input)));
  Payload out = run(input, frame);
  if (payloadType(out) != outputType())
    throw Error("stage '" + type_ + "' gave a " + payloadTypeName(payloadType(out)) +
                " but declares " + payloadTypeName(outputType()));
  return out;
}

Error Stage::optionError(const std::string& option, const std::string& problem) const {
  return Error("stage '" + type_ + "': option '" + option + "' " + problem);
}

void Stage::requirePositive(const std::string& option, double value) const {
  if (!(value > 0)) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "must be > 0 (got %g)", value);
    throw optionError(option, buf);
  }
}

void Stage::requireNonNegative(const std::string& option, double value) const {
  if (!(value >= 0)) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "must be >= 0 (got %g)", value);
    throw optionError(option, buf);
  }
}

}  // namespace voxcap
