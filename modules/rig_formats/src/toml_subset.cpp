#include "voxcap/rig_formats/toml_subset.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "voxcap/core/error.h"

namespace voxcap {

const TomlValue* TomlTable::find(const std::string& key) const {
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

namespace {

// A cursor over the text that knows its line, so every error says where.
class Parser {
 public:
  Parser(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  std::vector<TomlTable> parse() {
    std::vector<TomlTable> tables(1);
    std::set<std::string> names;
    while (true) {
      skipBlankAndComments(true);
      if (atEnd()) break;
      if (peek() == '[') {
        TomlTable table = header();
        if (!names.insert(table.name).second) fail("table [" + table.name + "] appears twice");
        tables.push_back(std::move(table));
      } else {
        TomlTable& table = tables.back();
        const std::string key = bareOrQuotedKey();
        skipSpaces();
        expect('=', "'=' after key '" + key + "'");
        skipSpaces();
        TomlValue value = parseValue();
        if (table.find(key))
          fail("key '" + key + "' appears twice in " +
               (table.name.empty() ? std::string("the top level") : "[" + table.name + "]"));
        table.entries.emplace_back(key, std::move(value));
      }
      endOfLine();
    }
    return tables;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw fileError(path_ + ":" + std::to_string(line_), problem);
  }
  bool atEnd() const { return i_ >= s_.size(); }
  char peek() const { return atEnd() ? '\0' : s_[i_]; }
  char get() {
    const char c = s_[i_++];
    if (c == '\n') ++line_;
    return c;
  }
  void expect(char c, const std::string& what) {
    if (peek() != c) fail("expected " + what);
    get();
  }
  void skipSpaces() {
    while (peek() == ' ' || peek() == '\t') get();
  }
  void skipComment() {
    if (peek() == '#')
      while (!atEnd() && peek() != '\n') get();
  }
  // Spaces, comments and (when `newlines`) line breaks.
  void skipBlankAndComments(bool newlines) {
    while (!atEnd()) {
      skipSpaces();
      skipComment();
      if (newlines && (peek() == '\n' || peek() == '\r')) {
        get();
        continue;
      }
      break;
    }
  }
  void endOfLine() {
    skipSpaces();
    skipComment();
    if (peek() == '\r') get();
    if (!atEnd() && peek() != '\n') fail(std::string("unexpected '") + peek() + "' after a value");
  }

  TomlTable header() {
    TomlTable table;
    table.line = line_;
    get();  // '['
    if (peek() == '[') fail("arrays of tables ([[...]]) are not supported");
    skipSpaces();
    table.name = bareOrQuotedKey();
    skipSpaces();
    if (peek() == '.') fail("dotted table names are not supported");
    expect(']', "']' closing the table header");
    return table;
  }

  std::string bareOrQuotedKey() {
    if (peek() == '"') return basicString();
    std::string key;
    while (!atEnd() &&
           (std::isalnum(static_cast<unsigned char>(peek())) || peek() == '_' || peek() == '-'))
      key += get();
    if (key.empty()) fail(std::string("expected a key, found '") + peek() + "'");
    if (peek() == '.') fail("dotted keys are not supported");
    return key;
  }

  std::string basicString() {
    get();  // '"'
    if (s_.compare(i_, 2, "\"\"") == 0) fail("multi-line strings are not supported");
    std::string out;
    while (true) {
      if (atEnd() || peek() == '\n') fail("unterminated string");
      const char c = get();
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      const char e = atEnd() ? '\0' : get();
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        default:
          fail(std::string("unsupported escape '\\") + e + "' in a string");
      }
    }
  }

  TomlValue parseValue() {
    TomlValue v;
    v.line = line_;
    const char c = peek();
    if (c == '"') {
      v.kind = TomlValue::Kind::kString;
      v.text = basicString();
    } else if (c == '\'') {
      fail("literal strings ('...') are not supported; use \"...\"");
    } else if (c == '{') {
      fail("inline tables are not supported");
    } else if (c == '[') {
      v.kind = TomlValue::Kind::kArray;
      get();
      while (true) {
        skipBlankAndComments(true);
        if (peek() == ']') {
          get();
          break;
        }
        if (atEnd()) fail("unterminated array");
        v.items.push_back(parseValue());
        skipBlankAndComments(true);
        if (atEnd()) fail("unterminated array");
        if (peek() == ',') {
          get();
        } else if (peek() != ']') {
          fail("expected ',' or ']' in an array");
        }
      }
    } else {
      std::string word;
      while (!atEnd() && !std::isspace(static_cast<unsigned char>(peek())) && peek() != ',' &&
             peek() != ']' && peek() != '#')
        word += get();
      if (word == "true" || word == "false") {
        v.kind = TomlValue::Kind::kBool;
        v.boolean = word == "true";
      } else {
        v.kind = TomlValue::Kind::kNumber;
        v.number = number(word);
      }
    }
    return v;
  }

  double number(std::string word) {
    if (word.empty()) fail("expected a value");
    if (word == "nan" || word == "+nan" || word == "-nan") return std::nan("");
    if (word == "inf" || word == "+inf") return HUGE_VAL;
    if (word == "-inf") return -HUGE_VAL;
    std::string digits;
    for (char c : word)
      if (c != '_') digits += c;
    if (digits.size() > 1 && digits[0] == '0' &&
        std::isalpha(static_cast<unsigned char>(digits[1])))
      fail("'" + word + "': hexadecimal, octal and binary numbers are not supported");
    char* end = nullptr;
    const double v = std::strtod(digits.c_str(), &end);
    if (end != digits.c_str() + digits.size()) fail("'" + word + "' is not a number");
    return v;
  }

  const std::string& s_;
  const std::string& path_;
  size_t i_ = 0;
  int line_ = 1;
};

}  // namespace

std::vector<TomlTable> parseToml(const std::string& text, const std::string& path) {
  return Parser(text, path).parse();
}

std::string tomlNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  // A float, not an integer, in TOML's eyes: Pose2Sim reads these as floats.
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string tomlString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace voxcap
