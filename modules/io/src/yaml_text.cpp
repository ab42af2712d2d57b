#include "voxcap/io/yaml_text.h"

#include "voxcap/core/error.h"

namespace voxcap {

YAML::Node parseYamlText(const std::string& text, const std::string& name, int first_line) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw fileError(
        name, "not valid YAML (line " + std::to_string(e.mark.line + first_line) + "): " + e.msg);
  }
}

}  // namespace voxcap
