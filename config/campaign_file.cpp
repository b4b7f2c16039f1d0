#include "config/campaign_file.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "config/controller_file.hpp"
#include "config/instance_file.hpp"
#include "config/scenario_file.hpp"
#include "config/verdict_rules_file.hpp"
#include "config/yaml_map.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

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

// A sweep value as its variant label shows it: a scalar as typed, a list or
// mapping as compact JSON.
std::string variant_text(const YAML::Node& value) {
  return value.IsScalar() ? value.Scalar() : yaml_to_json(value).dump();
}

constexpr int kMaxRepeats = 1000;
constexpr int kMaxDraws = 100000;
// Sweep fields beyond the controller's: `scenario.<path>` sets a scenario
// field; `parameter_set` sets the plant's and the model's parameter set.
constexpr std::string_view kScenarioPrefix = "scenario.";
constexpr const char* kBothParameterSets = "parameter_set";
// The back end's own iteration limit, whatever its option is called.
constexpr const char* kIterations = "iterations";
constexpr int kMaxRandomProblems = 100000;

std::vector<unsigned> seeds_list(YamlMap& map, const std::vector<unsigned>& fallback) {
  if (!map.has("seeds")) return fallback;
  std::vector<unsigned> seeds;
  for (double s : map.require_doubles("seeds")) {
    if (s < 0.0 || s != std::floor(s) || s > kMaxSeed) {
      map.fail("seeds", "expected integers in [0, " + std::to_string(kMaxSeed) + "]");
    }
    seeds.push_back(static_cast<unsigned>(s));
  }
  if (seeds.empty()) map.fail("seeds", "must not be empty");
  return seeds;
}

class CampaignLoader {
 public:
  CampaignLoader(std::string file, std::size_t max_runs)
      : file_(std::move(file)), max_runs_(max_runs) {}

  Campaign load() {
    const YAML::Node root = read_yaml_file(file_);
    try {
      return parse(root);
    } catch (const ConfigError& e) {
      throw ConfigError(file_, e.what());
    }
  }

 private:
  Campaign parse(const YAML::Node& root) {
    Campaign c;
    c.file = file_;
    YamlMap map(root, "");
    map.expect_keys({"campaign", "output", "seeds", "budget", "parameter_sets", "scenarios",
                     "controllers", "experiments", "open_loop", "verdict"});
    c.name = map.require_string("campaign");
    c.output_dir = map.get_string("output", "output/" + c.name);
    seeds_ = seeds_list(map, {1});
    budget_ = map.child_mapping("budget");
    parse_budget(budget_, "budget");  // checked here, applied per controller

    YamlMap sets(map.child("parameter_sets"), "parameter_sets");
    for (const auto& entry : map.child("parameter_sets")) {
      const std::string name = yaml_key(entry.first, "parameter_sets");
      parameter_sets_[name] = sets.child(name);
      parse_parameters(parameter_sets_[name], "parameter_sets." + name);
    }
    sets.finish();

    parse_scenarios(map);
    parse_controllers(map);
    parse_experiments(map, c);
    parse_open_loop(map, c);
    const nlohmann::ordered_json verdict = parse_verdict_rules(map.child("verdict"), "verdict");
    map.finish();

    Json experiments = Json::array();
    for (const ClosedLoopRun& run : c.closed_loop) {
      experiments.push_back({{"id", run.id}, {"definition", run.definition}});
    }
    Json problem_sets = Json::array(), open_loop = Json::array();
    for (const ProblemSetSpec& p : c.problem_sets) problem_sets.push_back(p.definition);
    for (const OpenLoopRun& r : c.open_loop) open_loop.push_back(r.definition);
    c.resolved = {{"campaign", c.name},           {"file", c.file},
                  {"source", yaml_to_json(root)}, {"closed_loop_runs", experiments},
                  {"problem_sets", problem_sets}, {"open_loop_runs", open_loop},
                  {"verdict", verdict}};
    return c;
  }

  // A parameter-set name used as `parameters:` becomes that set's mapping.
  void substitute_parameter_set(YAML::Node node, const std::string& key) {
    if (!node.IsMap()) return;  // the parser names what is wrong with it
    const YAML::Node value = node[key];
    if (value && value.IsScalar()) {
      const auto it = parameter_sets_.find(value.Scalar());
      if (it != parameter_sets_.end()) node[key] = YAML::Clone(it->second);
    }
  }

  void parse_scenarios(YamlMap& map) {
    if (!map.has("scenarios")) map.fail("scenarios", "is required (a list of scenarios)");
    const YAML::Node list = map.child("scenarios");
    if (!list.IsSequence() || list.size() == 0) map.fail("scenarios", "expected a non-empty list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "scenarios[" + std::to_string(i) + "]";
      YAML::Node yaml;
      std::string context;  // where errors point
      if (list[i].IsMap() && list[i]["file"]) {
        YamlMap entry(list[i], path);
        const std::string file =
            (fs::path(file_).parent_path() / entry.require_string("file")).lexically_normal();
        yaml = merged(read_yaml_file(file), entry.child_mapping("set"), entry.child_path("set"));
        entry.finish();
        context = file;
      } else {
        yaml = list[i];
      }
      if (yaml.IsMap() && yaml["plant"]) substitute_parameter_set(yaml["plant"], "parameters");
      Scenario scenario =
          context.empty() ? parse_scenario_at(yaml, path) : parse_scenario(yaml, context);
      if (scenario_yaml_.count(scenario.name)) {
        throw ConfigError(path + ".name", "scenario '" + scenario.name + "' is defined twice");
      }
      scenario_names_.push_back(scenario.name);
      scenario_yaml_[scenario.name] = yaml;
      scenarios_[scenario.name] = std::move(scenario);
    }
  }

  static Scenario parse_scenario_at(const YAML::Node& yaml, const std::string& path) {
    try {
      return parse_scenario(yaml, "");
    } catch (const ConfigError& e) {
      throw ConfigError(path, e.what());
    }
  }

  void parse_controllers(YamlMap& map) {
    if (!map.has("controllers")) map.fail("controllers", "is required (a list of controllers)");
    const YAML::Node list = map.child("controllers");
    if (!list.IsSequence() || list.size() == 0) {
      map.fail("controllers", "expected a non-empty list");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "controllers[" + std::to_string(i) + "]";
      YAML::Node yaml = list[i];  // not cloned: messages keep their line numbers
      if (yaml.IsMap() && !yaml["budget"] && budget_.IsMap()) yaml["budget"] = budget_;
      if (yaml.IsMap()) substitute_parameter_set(yaml, "model_parameters");
      const Controller controller = parse_controller(yaml, path, Objective::kVelocity);
      if (controller_yaml_.count(controller.name)) {
        throw ConfigError(path + ".name", "controller '" + controller.name + "' is defined twice");
      }
      controller_names_.push_back(controller.name);
      controller_yaml_[controller.name] = {yaml, path};
    }
  }

  Controller controller_for(const std::string& name, Objective objective,
                            const YAML::Node& yaml) const {
    return parse_controller(yaml, controller_yaml_.at(name).second, objective);
  }

  void parse_experiments(YamlMap& map, Campaign& c) {
    const YAML::Node list = map.child("experiments");
    if (list.IsNull()) {
      YAML::Node all;
      all["name"] = "all";
      add_experiment(all, "experiments", c);
      return;
    }
    if (!list.IsSequence()) map.fail("experiments", "expected a list of experiments");
    if (list.size() == 0) {
      map.fail("experiments",
               "is empty: list at least one, or leave the key out to run every "
               "scenario with every controller");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      add_experiment(list[i], "experiments[" + std::to_string(i) + "]", c);
    }
  }

  // What a sweep value (or a draw) sets: a controller field, a scenario field
  // (`scenario.` in the sweep), or the parameter set of both plant and model.
  // An `iterations` value is a controller field named by its solver.
  struct Assignment {
    enum class Target { kController, kScenario } target;
    std::string field;  // a dotted path in the controller's or the scenario's YAML
    YAML::Node value;
    std::string label = "";  // how the variant names the value; "" for the value itself
  };

  // A sweep value as written, or the value of `{label: NAME, value: VALUE}`
  // with its label: the variant then reads `field=NAME`.
  static std::pair<YAML::Node, std::string> labelled_value(const YAML::Node& value,
                                                           const std::string& path) {
    if (!value.IsMap() || !value["label"]) return {value, ""};
    YamlMap map(value, path);
    const std::string label = map.require_string("label");
    if (!map.has("value"))
      map.fail("value", "a labelled sweep value is {label: NAME, value: VALUE}");
    const YAML::Node inner = map.child("value");
    map.finish();
    if (label.empty() || label.find_first_of(",=[]{}") != std::string::npos) {
      throw ConfigError(path + ".label", "expected a non-empty name without , = [ ] { }");
    }
    return {inner, label};
  }
  struct Variant {
    std::string label;
    std::vector<Assignment> assignments;
  };

  // The sweep's fields, each value as its assignments.
  static std::vector<std::pair<std::string, std::vector<std::vector<Assignment>>>> sweep_fields(
      YamlMap& map) {
    std::vector<std::pair<std::string, std::vector<std::vector<Assignment>>>> fields;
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
          values.push_back(
              {{Target::kScenario, name.substr(kScenarioPrefix.size()), value, label}});
        } else {
          values.push_back({{Target::kController, name, value, label}});
        }
        for (std::size_t j = 0; j + 1 < values.size() && !label.empty(); ++j) {
          if (values[j].front().label == label) {
            map.fail("sweep",
                     "field '" + shortened(name) + "' has the label '" + label + "' twice");
          }
        }
      }
      fields.emplace_back(name, std::move(values));
    }
    return fields;
  }

  // K plant realisations: the scenario's uncertainty becomes random with
  // seeds 1..K (its own spread, else the suggested one), labelled draw=i.
  static std::vector<std::vector<Assignment>> draw_values(int draws) {
    std::vector<std::vector<Assignment>> values;
    for (int i = 1; i <= draws; ++i) {
      values.push_back(
          {{Assignment::Target::kScenario, "plant.uncertainty.kind", YAML::Node("random"), ""},
           {Assignment::Target::kScenario, "plant.uncertainty.seed", YAML::Node(i), ""}});
    }
    return values;
  }

  // Draws replace the uncertainty's kind: a named perturbation cannot also be drawn.
  void check_drawable(const std::string& scenario_name, const std::string& path) const {
    const YAML::Node plant = scenario_yaml_.at(scenario_name)["plant"];
    const YAML::Node uncertainty = plant && plant.IsMap() ? plant["uncertainty"] : YAML::Node();
    if (!uncertainty) return;
    const YAML::Node kind = uncertainty.IsMap() ? uncertainty["kind"] : uncertainty;
    const std::string text = kind && kind.IsScalar() ? kind.Scalar() : "random";
    if (text != "none" && text != "random") {
      throw ConfigError(path + ".draws", "scenario '" + scenario_name +
                                             "' has the named "
                                             "perturbation '" +
                                             shortened(text) +
                                             "'; draws need its uncertainty to be none or random");
    }
  }

  void add_experiment(const YAML::Node& node, const std::string& path, Campaign& c) {
    YamlMap map(node, path);
    const std::string experiment = map.require_string("name");
    const std::vector<std::string> scenarios = names_list(map, "scenarios", scenario_names_);
    const std::vector<std::string> controllers = names_list(map, "controllers", controller_names_);
    const std::vector<unsigned> seeds = seeds_list(map, seeds_);
    // The variants: the cartesian product over every sweep field, then the draws.
    auto fields = sweep_fields(map);
    const int draws = map.get_int_in("draws", 0, 0, kMaxDraws);
    map.finish();
    if (draws > 0) {
      for (const std::string& name : scenarios) check_drawable(name, path);
    }

    // Counted before the draws and variants are built: their product can be huge.
    double runs = static_cast<double>(scenarios.size()) * controllers.size() * seeds.size() *
                  std::max(draws, 1);
    for (const auto& field : fields) runs *= static_cast<double>(field.second.size());
    runs += static_cast<double>(c.closed_loop.size());
    if (runs > static_cast<double>(max_runs_)) {
      char count[32];
      std::snprintf(count, sizeof count, "%.0f", std::min(runs, 1e18));  // no cast out of range
      throw ConfigError(path, std::string("the campaign would have ") + count +
                                  " closed-loop runs, more than " + std::to_string(max_runs_) +
                                  ": split the study into several campaigns");
    }
    if (draws > 0) fields.emplace_back("draw", draw_values(draws));
    std::vector<Variant> variants{{"", {}}};
    for (const auto& [field, values] : fields) {
      std::vector<Variant> next;
      for (const Variant& variant : variants) {
        for (std::size_t v = 0; v < values.size(); ++v) {
          Variant extended = variant;
          extended.assignments.insert(extended.assignments.end(), values[v].begin(),
                                      values[v].end());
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

    for (const std::string& scenario_name : scenarios) {
      for (const Variant& variant : variants) {
        const auto [scenario_yaml, scenario] = scenario_variant(scenario_name, variant, path);
        for (const std::string& controller_name : controllers) {
          const YAML::Node yaml = controller_variant(controller_name, variant);
          Controller controller;
          try {
            controller = controller_for(controller_name, scenario.objective, yaml);
          } catch (const ConfigError& e) {
            throw ConfigError(path + ".sweep",
                              std::string(e.what()) + " (variant " + variant.label + ")");
          }
          for (unsigned seed : seeds) {
            ClosedLoopRun run;
            run.experiment = experiment;
            run.variant = variant.label;
            run.scenario = scenario;
            run.controller = controller;
            run.seed = seed;
            run.definition = {{"kind", "closed_loop"},
                              {"experiment", experiment},
                              {"variant", variant.label},
                              {"scenario", yaml_to_json(scenario_yaml)},
                              {"controller", yaml_to_json(yaml)},
                              {"seed", seed}};
            run.id = "cl-" + definition_hash(run.definition);
            if (!run_ids_.insert(run.id).second) {
              throw ConfigError(path, "run " + scenario_name + " / " + controller_name + " " +
                                          variant.label + " seed " + std::to_string(seed) +
                                          " appears twice in this experiment");
            }
            c.closed_loop.push_back(std::move(run));
          }
        }
      }
    }
  }

  // options.<the solver's iteration option>; an unknown solver is left to its own message.
  static std::string iteration_option_path(const YAML::Node& controller) {
    const YAML::Node solver = controller["solver"];
    const SolverEntry* entry = solver && solver.IsScalar() ? find_solver(solver.Scalar()) : nullptr;
    return entry ? "options." + std::string(entry->iteration_option) : "options.iterations";
  }

  static bool sets_any(const Variant& variant, Assignment::Target target) {
    return std::any_of(variant.assignments.begin(), variant.assignments.end(),
                       [&](const Assignment& a) { return a.target == target; });
  }

  // `base` with the variant's fields of `target` set, on a copy. (Assigning
  // to a YAML::Node that refers to `base` would overwrite `base` itself.)
  static YAML::Node with_fields(const YAML::Node& base, const Variant& variant,
                                Assignment::Target target) {
    YAML::Node yaml = YAML::Clone(base);
    for (const Assignment& a : variant.assignments) {
      // The value itself, not a clone: a clone would lose the line numbers
      // that a message about it points to.
      if (a.target != target) continue;
      set_path(yaml, a.field == kIterations ? iteration_option_path(yaml) : a.field, a.value);
    }
    return yaml;
  }

  // The scenario with the variant's scenario fields set (parsed again), or as read.
  std::pair<YAML::Node, Scenario> scenario_variant(const std::string& name, const Variant& variant,
                                                   const std::string& path) {
    if (!sets_any(variant, Assignment::Target::kScenario)) {
      return {scenario_yaml_.at(name), scenarios_.at(name)};
    }
    YAML::Node yaml = with_fields(scenario_yaml_.at(name), variant, Assignment::Target::kScenario);
    if (yaml["plant"]) substitute_parameter_set(yaml["plant"], "parameters");
    try {
      return {yaml, parse_scenario(yaml, "")};
    } catch (const ConfigError& e) {
      throw ConfigError(path + ".sweep", "scenario '" + name + "': " + std::string(e.what()) +
                                             " (variant " + variant.label + ")");
    }
  }

  // The controller's YAML with the variant's controller fields set.
  YAML::Node controller_variant(const std::string& name, const Variant& variant) {
    const YAML::Node& base = controller_yaml_.at(name).first;
    if (!sets_any(variant, Assignment::Target::kController)) return base;
    YAML::Node yaml = with_fields(base, variant, Assignment::Target::kController);
    substitute_parameter_set(yaml, "model_parameters");
    return yaml;
  }

  void parse_open_loop(YamlMap& root, Campaign& c) {
    if (!root.has("open_loop")) return;
    YamlMap map(root.child("open_loop"), "open_loop");
    const int repeats = map.get_int_in("repeats", 5, 1, kMaxRepeats);
    const std::vector<std::string> controllers = names_list(map, "controllers", controller_names_);
    const YAML::Node list = map.child("problem_sets");
    if (!list.IsSequence() || list.size() == 0) {
      map.fail("problem_sets", "expected a non-empty list of problem sets");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      c.problem_sets.push_back(
          parse_problem_set(list[i], "open_loop.problem_sets[" + std::to_string(i) + "]"));
    }
    map.finish();
    for (const ProblemSetSpec& set : c.problem_sets) {
      for (const std::string& name : controllers) {
        const YAML::Node& yaml = controller_yaml_.at(name).first;
        OpenLoopRun run;
        run.problem_set_id = set.id;
        run.problem_set = set.name;
        run.controller = controller_for(name, Objective::kVelocity, yaml);
        run.repeats = repeats;
        run.definition = {{"kind", "open_loop"},
                          {"problem_set", set.name},
                          {"problem_set_id", set.id},
                          {"controller", yaml_to_json(yaml)},
                          {"repeats", repeats}};
        run.id = "ol-" + definition_hash(run.definition);
        c.open_loop.push_back(std::move(run));
      }
    }
  }

  ProblemSetSpec parse_problem_set(const YAML::Node& node, const std::string& path) {
    ProblemSetSpec set;
    YamlMap map(node, path);
    set.name = map.require_string("name");
    const int kinds = map.has("random") + map.has("harvest") + map.has("file");
    if (kinds != 1) map.fail("name", "give exactly one of random, harvest or file");
    if (map.has("random")) {
      YamlMap r(map.child("random"), map.child_path("random"));
      RandomProblems p;
      p.count = r.get_int_in("count", p.count, 1, kMaxRandomProblems);
      p.seed = static_cast<unsigned>(r.get_int_in("seed", 1, 0, kMaxSeed));
      p.objective = r.get_enum("objective", kObjectiveNames, p.objective);
      p.horizon = r.get_int_in("horizon", p.horizon, 1, kMaxHorizon);
      p.discretisation = r.get_enum("discretisation", kDiscretisationNames, p.discretisation);
      r.finish();
      set.random = p;
    } else if (map.has("harvest")) {
      YamlMap h(map.child("harvest"), map.child_path("harvest"));
      HarvestedProblems p;
      const std::vector<std::string> scenarios = names_list(h, "scenarios", scenario_names_);
      const std::string controller = h.require_string("controller");
      if (!controller_yaml_.count(controller)) {
        h.fail("controller", "unknown controller '" + shortened(controller) + "'");
      }
      p.every = h.get_int("every", p.every);
      if (p.every < 1) h.fail("every", "must be at least 1");
      p.seed = static_cast<unsigned>(h.get_int_in("seed", 1, 0, kMaxSeed));
      h.finish();
      Json sources = Json::array();
      for (const std::string& name : scenarios) {
        p.scenarios.push_back(scenarios_.at(name));
        p.controllers.push_back(controller_for(controller, scenarios_.at(name).objective,
                                               controller_yaml_.at(controller).first));
        sources.push_back(yaml_to_json(scenario_yaml_.at(name)));
      }
      set.harvest = std::move(p);
      set.definition["harvest_scenarios"] = sources;
      set.definition["harvest_controller"] = yaml_to_json(controller_yaml_.at(controller).first);
    } else {
      set.file = (fs::path(file_).parent_path() / map.require_string("file")).lexically_normal();
      if (!fs::is_regular_file(set.file)) map.fail("file", "no such file: " + set.file);
    }
    Json spec = yaml_to_json(node);
    set.definition["name"] = set.name;
    set.definition["spec"] = spec;
    set.id = "ps-" + definition_hash(set.definition);
    map.finish();
    return set;
  }

  std::string file_;
  std::size_t max_runs_;
  std::vector<unsigned> seeds_;
  YAML::Node budget_;
  std::map<std::string, YAML::Node> parameter_sets_;
  std::vector<std::string> scenario_names_, controller_names_;
  std::map<std::string, Scenario> scenarios_;
  std::map<std::string, YAML::Node> scenario_yaml_;
  std::map<std::string, std::pair<YAML::Node, std::string>> controller_yaml_;  // with its path
  std::set<std::string> run_ids_;
};

}  // namespace

namespace {

// YAML aliases share nodes; JSON copies them. A file of nested aliases (an
// "alias bomb") would expand exponentially, so the copy has a size limit.
constexpr std::size_t kMaxJsonNodes = 1'000'000;

Json yaml_to_json(const YAML::Node& node, std::size_t& budget) {
  if (budget-- == 0) {
    throw ConfigError("top level", "expands to more than " + std::to_string(kMaxJsonNodes) +
                                       " values (nested YAML aliases?)");
  }
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      Json out = Json::object();
      for (const auto& entry : node) {
        out[yaml_key(entry.first, "")] = yaml_to_json(entry.second, budget);
      }
      return out;
    }
    case YAML::NodeType::Sequence: {
      Json out = Json::array();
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

Json yaml_to_json(const YAML::Node& node) {
  std::size_t budget = kMaxJsonNodes;
  return yaml_to_json(node, budget);
}

std::string definition_hash(const Json& definition) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char byte : definition.dump(-1, ' ', false, Json::error_handler_t::replace)) {
    hash ^= byte;
    hash *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return std::string(hex, 12);
}

Campaign load_campaign(const std::string& filename, std::size_t max_closed_loop_runs) {
  return CampaignLoader(filename, max_closed_loop_runs).load();
}

}  // namespace hst
