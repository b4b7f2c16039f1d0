#include "config/solver_options_file.hpp"

#include <vector>

#include "config/yaml_map.hpp"
#include "results/schema.hpp"

namespace hst {
namespace {

using Json = nlohmann::ordered_json;

// Reads each field an options struct visits; absent keys keep the default.
struct YamlFieldReader {
  YamlMap& map;

  void field(const char* key, double& value) { value = map.get_double(key, value); }
  void field(const char* key, int& value) { value = map.get_int(key, value); }
  void field(const char* key, bool& value) { value = map.get_bool(key, value); }
  void field(const char* key, std::string& value) { value = map.get_string(key, value); }
  template <typename Enum, std::size_t Size>
  void field(const char* key, Enum& value, const EnumNames<Enum, Size>& names) {
    value = map.get_enum(key, names, value);
  }
  // A mapping of library option: value, each value an integer, a number or a name.
  void field(const char* key, PassThroughOptions& values) {
    const YAML::Node node = map.child(key);
    if (node.IsNull()) return;
    if (!node.IsMap()) map.fail(key, "expected a mapping of option: value");
    YamlMap entries(node, map.child_path(key));
    for (const auto& entry : node) {
      const std::string name = entry.first.Scalar();
      const YAML::Node& value = entry.second;
      int integer = 0;
      double number = 0.0;
      if (!value.IsScalar()) {
        entries.fail(name, "must be a single value");
      } else if (YAML::convert<int>::decode(value, integer)) {
        values.emplace_back(name, integer);
      } else if (YAML::convert<double>::decode(value, number)) {  // finite, or an error:
        values.emplace_back(name, entries.get_double(name, 0.0));
      } else {
        values.emplace_back(name, value.Scalar());
      }
    }
  }
};

struct JsonFieldWriter {
  Json& out;

  template <typename Value>
  void field(const char* key, const Value& value) {
    out[key] = value;
  }
  template <typename Enum, std::size_t Size>
  void field(const char* key, Enum value, const EnumNames<Enum, Size>& names) {
    out[key] = enum_name(names, value);
  }
  void field(const char* key, const PassThroughOptions& values) {
    Json object = Json::object();
    for (const auto& [name, value] : values) {
      std::visit([&, &name = name](const auto& v) { object[name] = v; }, value);
    }
    out[key] = object;
  }
};

[[noreturn]] void unknown_solver(const std::string& name, const std::string& where) {
  std::vector<std::string> names;
  for (const SolverEntry& entry : registered_solvers()) names.emplace_back(entry.name);
  std::string message = "unknown solver '" + shortened(name) + "'";
  const std::string suggestion = closest_match(name, names);
  if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
  message += "; available:";
  for (const std::string& n : names) message += " " + n;
  throw ConfigError(where, message);
}

}  // namespace

SolverOptions read_solver_options(const std::string& name, const YAML::Node& options,
                                  const std::string& path, const std::string& name_key) {
  const SolverEntry* entry = find_solver(name);
  if (entry == nullptr) unknown_solver(name, path + "." + name_key);
  SolverOptions result = entry->defaults;
  YamlMap map(options, path + ".options");
  std::visit(
      [&](auto& o) {
        YamlFieldReader reader{map};
        o.visit_fields(reader);
      },
      result);
  map.finish();
  try {
    make_solver(result);  // validates every value, against the library's own registry too
  } catch (const ConfigError& e) {
    if (e.path().empty()) throw ConfigError(map.path(), e.detail());
    map.fail(e.path(), e.detail());
  }
  return result;
}

Json to_json(const SolverOptions& options) {
  Json fields = Json::object();
  std::visit(
      [&](auto o) {  // a copy: visit_fields hands out references
        JsonFieldWriter writer{fields};
        o.visit_fields(writer);
      },
      options);
  return {{schema::resolved::kSolverName, solver_entry(options).name},
          {schema::resolved::kSolverOptions, fields}};
}

std::unique_ptr<Solver> make_solver(const std::string& name, const YAML::Node& options) {
  return make_solver(read_solver_options(name, options));
}

}  // namespace hst
