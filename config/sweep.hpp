// A campaign experiment's sweep (configs/README.md): each field's values as
// the assignments they make to a controller's or a scenario's YAML, the
// draws of plant realisations, and the variants as the cartesian product
// of the fields. Pure functions of the YAML they are given.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "config/yaml_map.hpp"

namespace hst {

// What a sweep value (or a draw) sets: a controller field, a scenario field
// (`scenario.` in the sweep), or the parameter set of both plant and model.
// An `iterations` value is a controller field named by its solver.
struct Assignment {
  enum class Target { kController, kScenario } target;
  std::string field;  // a dotted path in the controller's or the scenario's YAML
  YAML::Node value;
  std::string label = "";  // how the variant names the value; "" for the value itself
};

// A point of the sweep: its label and what it sets.
struct Variant {
  std::string label;
  std::vector<Assignment> assignments;
};

// A sweep field's name and its values, each value as its assignments.
using SweepField = std::pair<std::string, std::vector<std::vector<Assignment>>>;

// The sweep's fields as `map` (an experiment) gives them, in order.
std::vector<SweepField> sweep_fields(YamlMap& map);

// K plant realisations: the scenario's uncertainty becomes random with
// seeds 1..K (its own spread, else the suggested one), labelled draw=i.
std::vector<std::vector<Assignment>> draw_values(int draws);

// Every variant: the cartesian product of the fields, labelled
// `field=value,...` in field order ("" without fields).
std::vector<Variant> expand_variants(const std::vector<SweepField>& fields);

// Whether the variant sets any field of `target`.
bool sets_any(const Variant& variant, Assignment::Target target);

// `base` with the variant's fields of `target` set, on a copy. (Assigning
// to a YAML::Node that refers to `base` would overwrite `base` itself.)
YAML::Node with_fields(const YAML::Node& base, const Variant& variant, Assignment::Target target);

}  // namespace hst
