#pragma once
// Text put into the HTML pages voxcap writes (report.html, batch.html).

#include <string>

namespace voxcap {

// `s` with &, <, > and " escaped, for element text and quoted attribute values.
std::string htmlEscape(const std::string& s);

}  // namespace voxcap
