#include "voxcap/pipeline/stage.h"

#include <cstdio>

namespace voxcap {

const SilhouetteSet* FrameContext::silhouettes() const {
  const auto it = latest.find(PayloadType::SilhouetteSet);
  return it == latest.end() ? nullptr : &std::get<SilhouetteSet>(it->second);
}

const CloudPayload* FrameContext::cloud() const {
  const auto it = latest.find(PayloadType::Cloud);
  return it == latest.end() ? nullptr : &std::get<CloudPayload>(it->second);
}

void Stage::initialize(const StageContext& context) {
  checkOptions();
  prepare(context);
}

Payload Stage::process(const Payload& input, FrameContext& frame) {
  if (payloadType(input) != inputType())
    throw Error("stage '" + type_ + "' takes a " + payloadTypeName(inputType()) + ", got a " +
                payloadTypeName(payloadType(input)));
  Payload out = run(input, frame);
  if (payloadType(out) != outputType())
    throw Error("stage '" + type_ + "' gave a " + payloadTypeName(payloadType(out)) + " but declares " +
                payloadTypeName(outputType()));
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
