#pragma once
// Strict YAML reading: every key of a map must be asked for, leftovers are
// errors; messages name the file, the line, the key path and what is allowed.
#include "flexmdo/util/errors.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <exception>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace flexmdo {

/// Whether `s` is valid UTF-8 without control characters (tab allowed).
bool is_utf8_text(const std::string& s);

// One YAML map read strictly: every key must be asked for; leftovers are errors.
/// One YAML map read strictly; unknown keys fail when it goes out of scope
/// (or at finish()).
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string& source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (!node_.IsMap()) fail(node_, path_ + " must be a map of key: value");
  }
  ~MapReader() noexcept(false) {
    if (std::uncaught_exceptions() == 0) finish();
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    const auto mark = at.Mark();
    throw InvalidInput(source_ + ":" + std::to_string(mark.line + 1) + ": " + what);
  }

  bool has(const std::string& key) {
    used_.insert(key);
    return node_[key].IsDefined() && !node_[key].IsNull();
  }
  YAML::Node child(const std::string& key) {
    used_.insert(key);
    const YAML::Node c = node_[key];
    if (!c.IsDefined() || c.IsNull()) fail(node_, "missing key " + path_ + "." + key);
    return c;
  }
  std::string path(const std::string& key) const { return path_ + "." + key; }
  const std::string& source() const { return source_; }

  double number(const std::string& key) { return as_number(child(key), path(key)); }
  double number(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const YAML::Node c = child(key);
    try {
      return c.as<bool>();
    } catch (const YAML::Exception&) {
      fail(c, path(key) + " = '" + c.as<std::string>("?") + "' is not true or false");
    }
  }
  std::string text(const std::string& key) {
    const YAML::Node c = child(key);
    if (!c.IsScalar()) fail(c, path(key) + " must be a text value");
    const std::string value = c.as<std::string>();
    if (!is_utf8_text(value)) fail(c, path(key) + " is not UTF-8 text (control or invalid bytes)");
    return value;
  }
  std::string text(const std::string& key, const std::string& fallback) { return has(key) ? text(key) : fallback; }
  std::vector<double> numbers(const std::string& key) {
    const YAML::Node c = child(key);
    if (!c.IsSequence()) fail(c, path(key) + " must be a list of numbers, e.g. [1.0, 2.0]");
    std::vector<double> out;
    for (std::size_t i = 0; i < c.size(); ++i) out.push_back(as_number(c[i], path(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  // A [root, tip] pair, or one number for both.
  std::pair<double, double> pair(const std::string& key, std::optional<double> fallback = std::nullopt) {
    if (!has(key)) {
      if (fallback) return {*fallback, *fallback};
      child(key);  // throws "missing key"
    }
    const YAML::Node c = child(key);
    if (c.IsScalar()) {
      const double v = as_number(c, path(key));
      return {v, v};
    }
    const auto v = numbers(key);
    if (v.size() != 2) fail(c, path(key) + " has " + std::to_string(v.size()) + " values; give [root, tip] or one value");
    return {v[0], v[1]};
  }

  void finish() {
    if (finished_) return;
    finished_ = true;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (used_.count(key) == 0) {
        std::string allowed;
        for (const auto& k : used_) allowed += (allowed.empty() ? "" : ", ") + k;
        fail(it->first, "unknown key '" + key + "' in " + path_ + " (allowed here: " + allowed + ")");
      }
    }
  }

 private:
  double as_number(const YAML::Node& c, const std::string& where) const {
    if (!c.IsScalar()) fail(c, where + " must be a number");
    try {
      const double v = c.as<double>();
      if (!std::isfinite(v)) fail(c, where + " = " + c.as<std::string>() + " is not finite");
      return v;
    } catch (const YAML::Exception&) {
      fail(c, where + " = '" + c.as<std::string>("?") + "' is not a number");
    }
  }

  YAML::Node node_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> used_;
  bool finished_ = false;
};

/// The top-level keys of a case file, one list for every reader: each part
/// belongs to one discipline's reader (docs/case-file.md).
///   loads:         aircraft, flight, gust, loads_options, aerodynamics, monitoring_stations
///   section sizer: materials, sections (and its outline, read by the condensation too)
///   condensation:  condensation
///   orchestrator:  study
///   free notes:    structure, panels (documentation of the case, not read)
inline constexpr const char* kCaseKeys[] = {"aircraft", "flight",    "gust",         "loads_options", "aerodynamics",
                                            "monitoring_stations",  "materials",    "sections",      "condensation",
                                            "study",    "structure", "panels"};

/// The top level of a case file read strictly: duplicate keys and keys not
/// in kCaseKeys fail (naming the line and the allowed keys); a reader asks
/// for its own parts with child() or has().
inline MapReader case_top_level(const YAML::Node& root, const std::string& source) {
  MapReader top(root, "case", source);
  for (const char* key : kCaseKeys) top.has(key);
  return top;
}

/// A validator's message ("beams[2] 'right_wing' strips[6]: cd0 = ... ") made
/// "source:line: message": the line of the key it names, looked up below
/// the list entries it names (beams[i], sections[j], strips[j], panels[j]),
/// else of the innermost of those entries, else of the document's start.
std::string locate_message(const YAML::Node& root, const std::string& source, const std::string& message);

/// Parses YAML text; a syntax error becomes InvalidInput "source:line: ...".
YAML::Node load_yaml(const std::string& text, const std::string& source);
/// Reads a whole file; InvalidInput naming it when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace flexmdo
