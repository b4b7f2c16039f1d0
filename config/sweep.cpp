#include "config/sweep.hpp"

#include <algorithm>

#include "solvers/registry.hpp"

namespace hst {
namespace {

// Sweep fields beyond the controller's: `scenario.<path>` sets a scenario
// field; `parameter_set` sets the plant's and the model's parameter set.
constexpr std::string_view kScenarioPrefix = "scenario.";
constexpr const char* kBothParameterSets = "parameter_set";
// The back end's own iteration limit, whatever its option is called.
constexpr const char* kIterations = "iterations";

// A sweep value as its variant label shows it: a scalar as typed, a list or
// mapping as compact JSON.
std::string variant_text(const YAML::Node& value) {
  return value.IsScalar() ? value.Scalar() : yaml_to_json(value).dump();
}

// A sweep value as written, or the value of `{label: NAME, value: VALUE}`
// with its label: the variant then reads `field=NAME`.
std::pair<YAML::Node, std::string> labelled_value(const YAML::Node& value,
                                                  const std::string& path) {
  if (!value.IsMap() || !value["label"]) return {value, ""};
  YamlMap map(value, path);
  const std::string label = map.require_string("label");
  if (!map.has("value")) map.fail("value", "a labelled sweep value is {label: NAME, value: VALUE}");
  const YAML::Node inner = map.child("value");
  map.finish();
  if (label.empty() || label.find_first_of(",=[]{}") != std::string::npos) {
    throw ConfigError(path + ".label", "expected a non-empty name without , = [ ] { }");
  }
  return {inner, label};
}

// options.<the solver's iteration option>; an unknown solver is left to its own message.
std::string iteration_option_path(const YAML::Node& controller) {
  const YAML::Node solver = controller["solver"];
  const SolverEntry* entry = solver && solver.IsScalar() ? find_solver(solver.Scalar()) : nullptr;
  return entry ? "options." + std::string(entry->iteration_option) : "options.iterations";
}

}  // namespace

std::vector<SweepField> sweep_fields(YamlMap& map) {
  std::vector<SweepField> fields;
  if (!map.has("sweep")) return fields;
  const YAML::Node node = map.child("sweep");
  if (!node.IsMap()) map.fail("sweep", "expected a mapping of field: [values]");
  YamlMap checked_keys(node, map.child_path("sweep"));  // names, no duplicates
  for (const auto& field : node) {
    const std::string name = field.first.Scalar();
    if (!field.second.IsSequence() || field.second.size() == 0) {
      map.fail("sweep", "field '" + shortened(name) + "' needs a non-empty list of values");
    }
    std::vector<std::vector<Assignment>> values;
    for (std::size_t i = 0; i < field.second.size(); ++i) {
      using Target = Assignment::Target;
      const auto [value, label] = labelled_value(
          field.second[i], map.child_path("sweep") + "." + name + "[" + std::to_string(i) + "]");
      if (name == kBothParameterSets) {
        values.push_back({{Target::kScenario, "plant.parameters", value, label},
                          {Target::kController, "model_parameters", value, label}});
      } else if (name == kIterations) {
        values.push_back({{Target::kController, kIterations, value, label}});
      } else if (name.rfind(kScenarioPrefix, 0) == 0 && name.size() > kScenarioPrefix.size()) {
        values.push_back({{Target::kScenario, name.substr(kScenarioPrefix.size()), value, label}});
      } else {
        values.push_back({{Target::kController, name, value, label}});
      }
      for (std::size_t j = 0; j + 1 < values.size() && !label.empty(); ++j) {
        if (values[j].front().label == label) {
          map.fail("sweep", "field '" + shortened(name) + "' has the label '" + label + "' twice");
        }
      }
    }
    fields.emplace_back(name, std::move(values));
  }
  return fields;
}

std::vector<std::vector<Assignment>> draw_values(int draws) {
  std::vector<std::vector<Assignment>> values;
  for (int i = 1; i <= draws; ++i) {
    values.push_back(
        {{Assignment::Target::kScenario, "plant.uncertainty.kind", YAML::Node("random"), ""},
         {Assignment::Target::kScenario, "plant.uncertainty.seed", YAML::Node(i), ""}});
  }
  return values;
}

std::vector<Variant> expand_variants(const std::vector<SweepField>& fields) {
  std::vector<Variant> variants{{"", {}}};
  for (const auto& [field, values] : fields) {
    std::vector<Variant> next;
    for (const Variant& variant : variants) {
      for (std::size_t v = 0; v < values.size(); ++v) {
        Variant extended = variant;
        extended.assignments.insert(extended.assignments.end(), values[v].begin(), values[v].end());
        const Assignment& first = values[v].front();
        const std::string value_text = field == "draw"        ? std::to_string(v + 1)
                                       : !first.label.empty() ? first.label
                                                              : variant_text(first.value);
        const std::string part = field + "=" + value_text;
        extended.label = variant.label.empty() ? part : variant.label + "," + part;
        next.push_back(std::move(extended));
      }
    }
    variants = std::move(next);
  }
  return variants;
}

bool sets_any(const Variant& variant, Assignment::Target target) {
  return std::any_of(variant.assignments.begin(), variant.assignments.end(),
                     [&](const Assignment& a) { return a.target == target; });
}

YAML::Node with_fields(const YAML::Node& base, const Variant& variant, Assignment::Target target) {
  YAML::Node yaml = YAML::Clone(base);
  for (const Assignment& a : variant.assignments) {
    // The value itself, not a clone: a clone would lose the line numbers
    // that a message about it points to.
    if (a.target != target) continue;
    set_path(yaml, a.field == kIterations ? iteration_option_path(yaml) : a.field, a.value);
  }
  return yaml;
}

}  // namespace hst
