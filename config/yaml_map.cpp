#include "config/yaml_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/text.hpp"

namespace hst {
namespace {

std::string where(const YAML::Node& node, const std::string& path) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return path;
  return path + " (line " + std::to_string(mark.line + 1) + ")";
}

}  // namespace

std::string shown(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + shortened(node.Scalar()) + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

std::string yaml_text(const YAML::Node& node, const std::string& path) {
  if (!is_valid_utf8(node.Scalar())) throw ConfigError(where(node, path), "is not UTF-8 text");
  return node.Scalar();
}

std::string yaml_to_name(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) throw ConfigError(where(node, path), "expected a name, got " + shown(node));
  if (node.Scalar().empty()) throw ConfigError(where(node, path), "must not be empty");
  return yaml_text(node, path);
}

std::string yaml_key(const YAML::Node& key, const std::string& mapping_path) {
  const std::string path = mapping_path.empty() ? "top level" : mapping_path;
  if (!key.IsScalar() || key.Scalar().empty()) {
    throw ConfigError(where(key, path),
                      "expected a name as key, got " + (key.IsScalar() ? "''" : shown(key)));
  }
  return yaml_text(key, path);
}

double yaml_to_double(const YAML::Node& node, const std::string& path) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    throw ConfigError(where(node, path), "expected a number, got " + shown(node));
  }
  if (!std::isfinite(value))
    throw ConfigError(where(node, path), "must be finite, got " + shown(node));
  return value;
}

YamlMap::YamlMap(YAML::Node node, std::string path) : node_(node), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(where(node_, path_.empty() ? "top level" : path_),
                      "expected a mapping of key: value, got " + shown(node_));
  }
  // yaml-cpp keeps the first of two equal keys silently; a user means one.
  std::set<std::string> seen;
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = yaml_key(entry.first, path_);
    if (!seen.insert(key).second) {
      throw ConfigError(where(entry.first, child_path(key)), "duplicate key");
    }
  }
}

std::string YamlMap::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool YamlMap::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

std::optional<YAML::Node> YamlMap::lookup(const std::string& key) {
  asked_.insert(key);
  if (!has(key)) return std::nullopt;
  return node_[key];
}

void YamlMap::fail(const std::string& key, const std::string& what) const {
  // A dotted key names a key of a nested mapping: report it at its own line.
  const auto dot = key.find('.');
  if (dot != std::string::npos && has(key.substr(0, dot)) && node_[key.substr(0, dot)].IsMap()) {
    YamlMap(node_[key.substr(0, dot)], child_path(key.substr(0, dot)))
        .fail(key.substr(dot + 1), what);
  }
  const YAML::Node value = has(key) ? node_[key] : node_;
  throw ConfigError(where(value, child_path(key)), what);
}

double YamlMap::get_double(const std::string& key, double fallback) {
  const auto value = lookup(key);
  return value ? yaml_to_double(*value, child_path(key)) : fallback;
}

double YamlMap::require_double(const std::string& key) {
  if (!has(key)) fail(key, "is required (a number)");
  return get_double(key, 0.0);
}

int YamlMap::get_int(const std::string& key, int fallback) {
  const auto value = lookup(key);
  if (!value) return fallback;
  int result = 0;
  if (!value->IsScalar() || !YAML::convert<int>::decode(*value, result)) {
    fail(key, "expected an integer, got " + shown(*value));
  }
  return result;
}

namespace {
std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}
}  // namespace

double YamlMap::get_double_in(const std::string& key, double fallback, double lo, double hi) {
  const double value = get_double(key, fallback);
  if (value < lo || value > hi) {
    fail(key, "must lie in [" + number_text(lo) + ", " + number_text(hi) + "], got " +
                  number_text(value));
  }
  return value;
}

int YamlMap::get_int_in(const std::string& key, int fallback, int lo, int hi) {
  const int value = get_int(key, fallback);
  if (value < lo || value > hi) {
    fail(key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(value));
  }
  return value;
}

bool YamlMap::get_bool(const std::string& key, bool fallback) {
  const auto value = lookup(key);
  if (!value) return fallback;
  bool result = false;
  if (!value->IsScalar() || !YAML::convert<bool>::decode(*value, result)) {
    fail(key, "expected true or false, got " + shown(*value));
  }
  return result;
}

std::string YamlMap::get_string(const std::string& key, const std::string& fallback) {
  const auto value = lookup(key);
  return value ? yaml_to_name(*value, child_path(key)) : fallback;
}

std::string YamlMap::require_string(const std::string& key) {
  if (!has(key)) fail(key, "is required (a name)");
  return get_string(key, "");
}

std::vector<double> YamlMap::require_doubles(const std::string& key) {
  const auto value = lookup(key);
  if (!value) fail(key, "is required (a list of numbers)");
  if (!value->IsSequence()) fail(key, "expected a list of numbers, got " + shown(*value));
  std::vector<double> out;
  for (std::size_t i = 0; i < value->size(); ++i) {
    out.push_back(yaml_to_double((*value)[i], child_path(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

YAML::Node YamlMap::child(const std::string& key) {
  const auto value = lookup(key);
  return value ? *value : YAML::Node();
}

YAML::Node YamlMap::child_mapping(const std::string& key) {
  const YAML::Node node = child(key);
  if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
    throw ConfigError(where(node, child_path(key)),
                      "expected a mapping of key: value, got " + shown(node));
  }
  return node;
}

void YamlMap::expect_keys(const std::vector<std::string>& known) {
  const std::set<std::string> asked = asked_;
  asked_.insert(known.begin(), known.end());
  finish();
  asked_ = asked;
}

void YamlMap::finish() const {
  if (!node_.IsMap()) return;
  const std::vector<std::string> known(asked_.begin(), asked_.end());
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (asked_.count(key)) continue;
    std::string message = "unknown key '" + shortened(key) + "'";
    const std::string suggestion = closest_match(key, known);
    if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
    throw ConfigError(where(entry.first, child_path(key)), message);
  }
}

namespace {

// YAML aliases share nodes; JSON copies them. A file of nested aliases (an
// "alias bomb") would expand exponentially, so the copy has a size limit.
constexpr std::size_t kMaxJsonNodes = 1'000'000;

nlohmann::ordered_json yaml_to_json(const YAML::Node& node, std::size_t& budget) {
  if (budget-- == 0) {
    throw ConfigError("top level", "expands to more than " + std::to_string(kMaxJsonNodes) +
                                       " values (nested YAML aliases?)");
  }
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::ordered_json out = nlohmann::ordered_json::object();
      for (const auto& entry : node) {
        out[yaml_key(entry.first, "")] = yaml_to_json(entry.second, budget);
      }
      return out;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::ordered_json out = nlohmann::ordered_json::array();
      for (const auto& item : node) out.push_back(yaml_to_json(item, budget));
      return out;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = yaml_text(node, "a value");
      if (node.Tag() == "!") return text;  // quoted: a string
      if (text == "true" || text == "false") return text == "true";
      long long integer;
      if (YAML::convert<long long>::decode(node, integer)) return integer;
      double real;
      if (YAML::convert<double>::decode(node, real)) return real;
      return text;
    }
    default:
      return nullptr;
  }
}

}  // namespace

nlohmann::ordered_json yaml_to_json(const YAML::Node& node) {
  std::size_t budget = kMaxJsonNodes;
  return yaml_to_json(node, budget);
}

// Merges `overrides` into `base` in place (mappings merge, everything else
// is replaced). No cloning: YAML::Clone drops the line numbers that error
// messages point to.
YAML::Node merged(YAML::Node base, const YAML::Node& overrides, const std::string& path) {
  if (!overrides || overrides.IsNull()) return base;
  if (!base.IsMap() || !overrides.IsMap()) return overrides;
  for (const auto& entry : overrides) {
    const std::string key = yaml_key(entry.first, path);
    base[key] = base[key] ? merged(base[key], entry.second, path + "." + key) : entry.second;
  }
  return base;
}

// Sets `dotted.key` in a mapping, creating the mappings on the way.
void set_path(YAML::Node node, const std::string& dotted, const YAML::Node& value) {
  const auto dot = dotted.find('.');
  if (dot == std::string::npos) {
    node[dotted] = value;
    return;
  }
  const std::string head = dotted.substr(0, dot);
  if (!node[head] || !node[head].IsMap()) node[head] = YAML::Node(YAML::NodeType::Map);
  set_path(node[head], dotted.substr(dot + 1), value);
}

std::vector<std::string> names_list(YamlMap& map, const std::string& key,
                                    const std::vector<std::string>& all) {
  if (!map.has(key)) return all;
  const YAML::Node node = map.child(key);
  if (node.IsScalar() && node.Scalar() == "all") return all;
  if (!node.IsSequence() || node.size() == 0) {
    map.fail(key, "expected 'all' or a non-empty list of names");
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string name =
        yaml_to_name(node[i], map.child_path(key) + "[" + std::to_string(i) + "]");
    if (std::find(all.begin(), all.end(), name) == all.end()) {
      std::string message = "unknown name '" + shortened(name) + "'";
      const std::string suggestion = closest_match(name, all);
      if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
      map.fail(key, message);
    }
    names.push_back(name);
  }
  return names;
}

}  // namespace hst
