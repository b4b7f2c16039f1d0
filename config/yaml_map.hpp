// Typed, strict reading of one YAML mapping: every read names the YAML path
// and line on failure, and finish() rejects any key that was never read, with
// a "did you mean" suggestion. Solver options and input files both use it, so
// an unknown or ill-typed entry is an error everywhere, never ignored.
#pragma once

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/config_error.hpp"
#include "core/enum_names.hpp"
#include "core/text.hpp"

namespace hst {

class YamlMap {
 public:
  // A null or missing node reads as an empty mapping.
  YamlMap(YAML::Node node, std::string path);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;

  double get_double(const std::string& key, double fallback);
  double require_double(const std::string& key);
  int get_int(const std::string& key, int fallback);
  // The value checked to lie in [lo, hi] ("must lie in [lo, hi]" otherwise).
  double get_double_in(const std::string& key, double fallback, double lo, double hi);
  int get_int_in(const std::string& key, int fallback, int lo, int hi);
  bool get_bool(const std::string& key, bool fallback);
  std::string get_string(const std::string& key, const std::string& fallback);
  std::string require_string(const std::string& key);
  std::vector<double> require_doubles(const std::string& key);
  template <typename Enum, std::size_t Size>
  Enum get_enum(const std::string& key, const EnumNames<Enum, Size>& names, Enum fallback) {
    const std::string name = get_string(key, std::string(enum_name(names, fallback)));
    const auto value = enum_from_name(names, name);
    if (!value) fail(key, "expected " + enum_choices(names) + ", got '" + shortened(name) + "'");
    return *value;
  }
  // The raw child (marked as read): for nested mappings and free-form options.
  YAML::Node child(const std::string& key);
  // The child, which must be a mapping when given (absent or null: none);
  // anything else fails here, with its path and line, not where it is used.
  YAML::Node child_mapping(const std::string& key);
  std::string child_path(const std::string& key) const;

  // Checks on values that have been read.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  // Throws on the first key that no getter asked for, so call it last.
  void finish() const;
  // finish() against a fixed list of keys, before reading any: for mappings
  // with required keys, so that a misspelt key is reported as a typo rather
  // than as a missing required key.
  void expect_keys(const std::vector<std::string>& known);

 private:
  std::optional<YAML::Node> lookup(const std::string& key);

  YAML::Node node_;
  std::string path_;
  std::set<std::string> asked_;  // every key a getter asked for: the valid ones
};

// A scalar node read as a finite double, or a ConfigError naming `path`.
double yaml_to_double(const YAML::Node& node, const std::string& path);

// A scalar node read as a non-empty name, or a ConfigError naming `path`:
// wherever a name is expected, a list, a mapping or "" is an error.
std::string yaml_to_name(const YAML::Node& node, const std::string& path);

// A scalar's text, which must be UTF-8 (it goes into JSON records).
std::string yaml_text(const YAML::Node& node, const std::string& path);

// A mapping's key as a name (a list or mapping as a key is an error).
std::string yaml_key(const YAML::Node& key, const std::string& mapping_path);

// A node as a message shows it: a scalar quoted and cut to a bounded length,
// else what kind of node it is. Messages never echo an unbounded value.
std::string shown(const YAML::Node& node);

// The node as JSON: a quoted scalar a string, true/false a boolean, an
// integer or a real a number. Throws past a million values (an "alias
// bomb" of nested YAML aliases would expand exponentially).
nlohmann::ordered_json yaml_to_json(const YAML::Node& node);

// Merges `overrides` into `base` in place (mappings merge, everything else
// is replaced). No cloning: YAML::Clone drops the line numbers that error
// messages point to.
YAML::Node merged(YAML::Node base, const YAML::Node& overrides, const std::string& path);

// Sets `dotted.key` in a mapping, creating the mappings on the way.
void set_path(YAML::Node node, const std::string& dotted, const YAML::Node& value);

// The list of names at `key`, each one of `all`: every one when the key is
// absent or `all`; an unknown name fails with a "did you mean".
std::vector<std::string> names_list(YamlMap& map, const std::string& key,
                                    const std::vector<std::string>& all);

}  // namespace hst
