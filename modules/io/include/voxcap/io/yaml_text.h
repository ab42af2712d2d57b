#pragma once
// YAML text parsed with yaml-cpp, with its syntax errors given as voxcap::Error naming the file
// and line, as every YAML reader of voxcap reports them (rig.yaml, pipelines, manifests, other
// tools' calibrations).

#include <yaml-cpp/yaml.h>

#include <string>

namespace voxcap {

// `text` as YAML. A syntax error throws fileError(name, "not valid YAML (line N): ..."), N
// counted from `first_line`: the line of the file that `text` starts at (2 when a header line was
// cut off before parsing).
YAML::Node parseYamlText(const std::string& text, const std::string& name, int first_line = 1);

}  // namespace voxcap
