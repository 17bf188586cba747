#pragma once
// Private to the project's sources: strict reading of YAML maps for world files and
// component settings. Every key read is checked for type and range; expect_keys() rejects
// keys a block does not know; errors are ConfigError naming file, line, field and value.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "activeslam/common/config_error.hpp"
#include "activeslam/common/pose2.hpp"

namespace activeslam::common {

inline std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  YAML::Emitter e;
  e << YAML::Flow << n;
  std::string s = e.c_str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return "'" + s + "'";
}

// The whole text of a settings file; one that cannot be opened is a ConfigError naming it
// ("cannot open the <what>"). A directory opens but reads as nothing, which would pass for an
// empty file (all defaults); a device can read without end. Both are refused; pipes
// (--slam-config <(...)) are read like files, up to the same size.
constexpr std::size_t kMaxSettingsFileBytes = std::size_t{1} << 20;
inline std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path, "", "a directory, where the " + what + " was expected");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open the " + what);
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxSettingsFileBytes)
      throw ConfigError(path, "", "larger than 1 MiB, too large for the " + what);
  }
  if (in.bad()) throw ConfigError(path, "", "cannot read the " + what);
  return text;
}

// Parses YAML text; a syntax error is a ConfigError naming the source and its line.
inline YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1), "", "malformed YAML: " + e.msg);
  }
}

// A YAML map read strictly: expect_keys() rejects keys the block does not know.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node.IsMap()) fail(path_, "expected a map", node);
  }

  [[noreturn]] void fail(const std::string& field, const std::string& problem,
                         const YAML::Node& value) const {
    std::string where = file_;
    if (value.IsDefined() && value.Mark().line >= 0)
      where += ":" + std::to_string(value.Mark().line + 1);
    throw ConfigError(where, field, problem + ", got " + show(value));
  }
  [[noreturn]] void fail_missing(const std::string& key) const {
    std::string where = file_;
    if (node_.Mark().line >= 0) where += ":" + std::to_string(node_.Mark().line + 1);
    throw ConfigError(where, field(key), "missing required key '" + key + "'");
  }

  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node get(const std::string& key) {
    YAML::Node n = node_[key];
    if (!n) fail_missing(key);
    return n;
  }

  double number(const YAML::Node& n, const std::string& f) const {
    if (!n.IsScalar()) fail(f, "expected a number", n);
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(f, "expected a number", n);
    }
    if (!std::isfinite(v)) fail(f, "expected a finite number", n);
    return v;
  }
  double number(const std::string& key) { return number(get(key), field(key)); }
  double number(const std::string& key, double dflt) { return has(key) ? number(key) : dflt; }
  double positive(const std::string& key, double dflt) {
    const double v = number(key, dflt);
    if (!(v > 0.0)) fail(field(key), "must be > 0", node_[key]);
    return v;
  }
  double positive(const std::string& key) {
    const double v = number(key);
    if (!(v > 0.0)) fail(field(key), "must be > 0", node_[key]);
    return v;
  }
  double non_negative(const std::string& key, double dflt) {
    const double v = number(key, dflt);
    if (!(v >= 0.0)) fail(field(key), "must be >= 0", node_[key]);
    return v;
  }

  int integer(const std::string& key, int dflt, int min_value, int max_value) {
    if (!has(key)) return dflt;
    YAML::Node n = get(key);
    int v;
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(field(key), "expected an integer", n);
    }
    if (v < min_value) fail(field(key), "must be >= " + std::to_string(min_value), n);
    // Upper bounds keep a typo from turning into a run that hangs or exhausts memory.
    if (v > max_value) fail(field(key), "must be <= " + std::to_string(max_value), n);
    return v;
  }

  bool boolean(const std::string& key, bool dflt) {
    if (!has(key)) return dflt;
    YAML::Node n = get(key);
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(field(key), "expected true or false", n);
    }
  }

  std::string string(const std::string& key, const std::string& dflt) {
    return has(key) ? string(key) : dflt;
  }
  std::string string(const std::string& key) {
    YAML::Node n = get(key);
    if (!n.IsScalar()) fail(field(key), "expected a string", n);
    return n.as<std::string>();
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& f, size_t count) const {
    if (!n.IsSequence() || n.size() != count)
      fail(f, "expected a list of " + std::to_string(count) + " numbers", n);
    std::vector<double> out;
    for (size_t i = 0; i < count; ++i)
      out.push_back(number(n[i], f + "[" + std::to_string(i) + "]"));
    return out;
  }
  Vec2 vec2(const YAML::Node& n, const std::string& f) const {
    const auto v = numbers(n, f, 2);
    return {v[0], v[1]};
  }
  Vec2 vec2(const std::string& key) { return vec2(get(key), field(key)); }
  /// [x_m, y_m, yaw_rad], the yaw wrapped as Pose2 keeps it.
  Pose2 pose(const std::string& key) {
    const auto v = numbers(get(key), field(key), 3);
    return {v[0], v[1], wrap_angle(v[2])};
  }
  Pose2 pose(const std::string& key, const Pose2& dflt) { return has(key) ? pose(key) : dflt; }

  std::vector<Vec2> points(const std::string& key, size_t min_count) {
    YAML::Node n = get(key);
    if (!n.IsSequence() || n.size() < min_count)
      fail(field(key), "expected a list of at least " + std::to_string(min_count) +
                           " [x, y] points", n);
    std::vector<Vec2> out;
    for (size_t i = 0; i < n.size(); ++i)
      out.push_back(vec2(n[i], field(key) + "[" + std::to_string(i) + "]"));
    return out;
  }

  MapReader map(const std::string& key) { return MapReader(get(key), field(key), file_); }

  // Unknown keys are errors: a misspelt optional key would otherwise be silently ignored.
  // Checked before any field is read, so a misspelt required key is reported as what it is.
  void expect_keys(const std::vector<std::string>& allowed) const {
    for (const auto& kv : node_) {
      // A list or map as a key ("{[3, 2]: 1}") has no name to check, and as<std::string>
      // would throw yaml-cpp's conversion error instead of naming the file and field.
      if (!kv.first.IsScalar())
        fail(path_.empty() ? "(top level)" : path_, "expected a key name, not a list or map", kv.first);
      const std::string k = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      std::string list, hint;
      for (const auto& a : allowed) {
        list += (list.empty() ? "" : ", ") + a;
        if (hint.empty() && !k.empty() && (a.rfind(k, 0) == 0 || k.rfind(a, 0) == 0))
          hint = " - did you mean '" + a + "'?";
      }
      fail(field(k), "unknown key '" + k + "'" + hint + " (known: " + list + ")", kv.first);
    }
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& file_;
};


}  // namespace activeslam::common
