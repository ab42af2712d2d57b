#include "voxcap/pipeline/options.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

std::string numberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

double parseNumber(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
    throw std::invalid_argument("a number");
  return v;
}

}  // namespace

void Options::add(const std::string& name, const std::string& help, double* target, double def) {
  *target = def;
  entries_.push_back({{name, help, "number", numberText(def), ""},
                      [target](const std::string& s) { *target = parseNumber(s); },
                      [target] { return numberText(*target); }});
}

void Options::add(const std::string& name, const std::string& help, int* target, int def) {
  *target = def;
  entries_.push_back({{name, help, "integer", std::to_string(def), ""},
                      [target](const std::string& s) {
                        double v = 0;
                        try {
                          v = parseNumber(s);
                        } catch (const std::invalid_argument&) {
                          throw std::invalid_argument("an integer");
                        }
                        if (v != std::floor(v) || std::fabs(v) > 2e9)
                          throw std::invalid_argument("an integer");
                        *target = static_cast<int>(v);
                      },
                      [target] { return std::to_string(*target); }});
}

void Options::add(const std::string& name, const std::string& help, bool* target, bool def) {
  *target = def;
  entries_.push_back({{name, help, "bool", def ? "true" : "false", ""},
                      [target](const std::string& s) {
                        if (s == "true" || s == "1" || s == "yes" || s == "on")
                          *target = true;
                        else if (s == "false" || s == "0" || s == "no" || s == "off")
                          *target = false;
                        else
                          throw std::invalid_argument("true or false");
                      },
                      [target] { return std::string(*target ? "true" : "false"); }});
}

void Options::add(const std::string& name, const std::string& help, std::string* target,
                  std::string def) {
  *target = def;
  entries_.push_back({{name, help, "text", def, ""},
                      [target](const std::string& s) { *target = s; },
                      [target] { return *target; }});
}

const Options::Entry* Options::find(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.info.name == name) return &e;
  return nullptr;
}

bool Options::has(const std::string& name) const { return find(name) != nullptr; }

std::string Options::names() const {
  std::string s;
  for (const Entry& e : entries_) s += (s.empty() ? "" : ", ") + e.info.name;
  return s.empty() ? "(none)" : s;
}

void Options::set(const std::string& name, const std::string& value) {
  const Entry* e = find(name);
  if (!e)
    throw Error("stage '" + owner_ + "': unknown option '" + name + "'; valid options: " + names());
  try {
    e->parse(value);
  } catch (const std::invalid_argument& what) {
    throw Error("stage '" + owner_ + "': option '" + name + "' must be " + what.what() + ", got '" +
                value + "'");
  }
}

std::vector<OptionInfo> Options::list() const {
  std::vector<OptionInfo> out;
  for (const Entry& e : entries_) {
    OptionInfo info = e.info;
    info.value = e.current();
    out.push_back(info);
  }
  return out;
}

}  // namespace voxcap
