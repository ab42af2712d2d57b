#include "voxcap/batch/manifest.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <filesystem>
#include <set>
#include <sstream>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/yaml_text.h"
#include "voxcap/pipeline/pipeline.h"
#include "voxcap/pipeline/runner.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

const char* const kTakeKeys = "dataset, name, pipeline, overrides, frames";
const char* const kTopKeys = "pipeline, overrides, takes";

std::string resolved(const std::string& path, const std::string& base_dir) {
  if (path.empty() || base_dir.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

// A take's folder name: letters, digits, '.', '_' and '-' kept, anything else '_'.
std::string folderName(const std::string& s) {
  std::string out;
  for (char c : s)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
  if (out.empty() || out == "." || out == "..") out = "take";
  return out;
}

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// Names given or derived, made unique; an explicit name given twice is an error.
void finishTakes(Manifest& m, const std::vector<bool>& named) {
  if (m.takes.empty()) throw fileError(m.path, "lists no takes");
  std::set<std::string> used;
  for (std::size_t i = 0; i < m.takes.size(); ++i) {
    Take& t = m.takes[i];
    const std::string where = m.path + ":" + std::to_string(t.line);
    if (t.dataset.empty()) throw Error(where + ": the take has no dataset");
    if (t.pipeline.empty())
      throw Error(where + ": the take has no pipeline (give `pipeline` for the take or for all)");
    try {
      for (const std::string& o : t.overrides) parseOverride(o);
      int first = 0, end = -1;
      if (!t.frames.empty()) parseFrameRange(t.frames, first, end);
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    if (named[i]) {
      if (t.name != folderName(t.name))
        throw Error(where + ": take name '" + t.name +
                    "' is not a folder name (letters, digits, '.', '_' and '-')");
      if (!used.insert(t.name).second)
        throw Error(where + ": take name '" + t.name + "' is used twice");
    }
  }
  for (std::size_t i = 0; i < m.takes.size(); ++i) {
    if (named[i]) continue;
    Take& t = m.takes[i];
    fs::path folder = fs::path(t.dataset).lexically_normal();
    if (folder.filename().empty()) folder = folder.parent_path();  // "walk/" names walk
    const std::string stem = folderName(folder.filename().string());
    std::string name = stem;
    for (int k = 2; used.count(name); ++k) name = stem + "-" + std::to_string(k);
    used.insert(name);
    t.name = name;
  }
}

std::vector<std::string> overridesOf(const YAML::Node& node, const std::string& where) {
  if (node.IsScalar()) return splitWords(node.as<std::string>());
  if (!node.IsSequence())
    throw Error(where + ": overrides must be a list of --<stage>.<option>=<value>");
  std::vector<std::string> out;
  for (const YAML::Node& o : node) {
    if (!o.IsScalar())
      throw Error(where + ": each override must be one --<stage>.<option>=<value>");
    out.push_back(o.as<std::string>());
  }
  return out;
}

std::string scalarOf(const YAML::Node& node, const std::string& key, const std::string& where) {
  if (!node.IsScalar()) throw Error(where + ": `" + key + "` must be a single value");
  return node.as<std::string>();
}

Manifest parseYaml(const std::string& text, const std::string& name, const std::string& base) {
  const YAML::Node root = parseYamlText(text, name);
  Manifest m;
  m.path = name;
  std::string pipeline;
  std::vector<std::string> overrides;
  // reset() rebinds; `=` on a yaml-cpp node would overwrite the node it refers to (the root).
  YAML::Node takes;
  takes.reset(root);
  bool has_takes = false;
  if (root.IsMap()) {
    for (const auto& kv : root) {
      const std::string where = name + ":" + std::to_string(kv.first.Mark().line + 1);
      const std::string key = kv.first.IsScalar() ? kv.first.as<std::string>() : "?";
      if (key == "pipeline")
        pipeline = resolved(scalarOf(kv.second, key, where), base);
      else if (key == "overrides")
        overrides = overridesOf(kv.second, where);
      else if (key == "takes")
        takes.reset(kv.second), has_takes = true;
      else
        throw Error(where + ": unknown key '" + key + "'; valid keys: " + kTopKeys);
    }
    if (!has_takes) throw fileError(name, "has no `takes` list");
  }
  if (!takes.IsSequence())
    throw fileError(name, "a manifest is a list of takes, or a map with a `takes` list");
  std::vector<bool> named;
  for (const YAML::Node& item : takes) {
    Take t;
    t.line = item.Mark().line + 1;
    const std::string where = name + ":" + std::to_string(t.line);
    t.pipeline = pipeline;
    t.overrides = overrides;
    bool has_name = false;
    if (item.IsScalar()) {
      t.dataset = resolved(item.as<std::string>(), base);
    } else if (item.IsMap()) {
      for (const auto& kv : item) {
        const std::string key = kv.first.IsScalar() ? kv.first.as<std::string>() : "?";
        if (key == "dataset")
          t.dataset = resolved(scalarOf(kv.second, key, where), base);
        else if (key == "name")
          t.name = scalarOf(kv.second, key, where), has_name = true;
        else if (key == "pipeline")
          t.pipeline = resolved(scalarOf(kv.second, key, where), base);
        else if (key == "overrides") {
          const std::vector<std::string> own = overridesOf(kv.second, where);
          t.overrides.insert(t.overrides.end(), own.begin(), own.end());
        } else if (key == "frames")
          t.frames = scalarOf(kv.second, key, where);
        else
          throw Error(where + ": unknown key '" + key + "'; valid keys: " + kTakeKeys);
      }
    } else {
      throw Error(where + ": a take is a dataset folder or a map (" + kTakeKeys + ")");
    }
    m.takes.push_back(std::move(t));
    named.push_back(has_name);
  }
  finishTakes(m, named);
  return m;
}

// One CSV line into cells: commas separate, double quotes group ("" is a quote).
std::vector<std::string> csvCells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        cells.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        cells.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  for (std::string& s : cells) {
    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? "" : s.substr(a, b - a + 1);
  }
  return cells;
}

Manifest parseCsv(const std::string& text, const std::string& name, const std::string& base) {
  Manifest m;
  m.path = name;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  std::vector<std::string> columns;
  std::vector<bool> named;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::vector<std::string> cells = csvCells(line);
    const std::string where = name + ":" + std::to_string(n);
    if (columns.empty()) {
      columns = cells;
      const std::set<std::string> valid = {"dataset", "name", "pipeline", "overrides", "frames"};
      std::set<std::string> seen;
      for (const std::string& c : columns) {
        if (!valid.count(c))
          throw Error(where + ": unknown column '" + c + "'; valid columns: " + kTakeKeys);
        if (!seen.insert(c).second) throw Error(where + ": column '" + c + "' is given twice");
      }
      if (!seen.count("dataset")) throw Error(where + ": the header has no `dataset` column");
      continue;
    }
    if (cells.size() > columns.size())
      throw Error(where + ": " + std::to_string(cells.size()) + " cells under a header of " +
                  std::to_string(columns.size()));
    Take t;
    t.line = n;
    bool has_name = false;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string& c = columns[i];
      if (c == "dataset")
        t.dataset = resolved(cells[i], base);
      else if (c == "name")
        t.name = cells[i], has_name = !cells[i].empty();
      else if (c == "pipeline")
        t.pipeline = resolved(cells[i], base);
      else if (c == "overrides")
        t.overrides = splitWords(cells[i]);
      else if (c == "frames")
        t.frames = cells[i];
    }
    m.takes.push_back(std::move(t));
    named.push_back(has_name);
  }
  if (columns.empty())
    throw fileError(name, "is empty (expected a header such as dataset,pipeline)");
  finishTakes(m, named);
  return m;
}

}  // namespace

Manifest parseManifest(const std::string& text, const std::string& name,
                       const std::string& base_dir) {
  const bool csv = fs::path(name).extension() == ".csv";
  return csv ? parseCsv(text, name, base_dir) : parseYaml(text, name, base_dir);
}

Manifest readManifest(const std::string& path) {
  const std::string text = readTextFile(path, "manifest not found or unreadable");
  return parseManifest(text, path, fs::absolute(path).parent_path().string());
}

}  // namespace voxcap
