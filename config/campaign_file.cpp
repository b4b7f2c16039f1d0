#include "config/campaign_file.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "config/campaign_catalog.hpp"
#include "config/controller_file.hpp"
#include "config/instance_file.hpp"
#include "config/problem_set_file.hpp"
#include "config/scenario_file.hpp"
#include "config/sweep.hpp"
#include "config/verdict_rules_file.hpp"
#include "config/yaml_map.hpp"
#include "results/run_identity.hpp"
#include "results/schema.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr int kMaxDraws = 100000;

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
      : file_(std::move(file)), max_runs_(max_runs) {
    catalog_.file = file_;
  }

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
    parse_open_loop(map, catalog_, c);
    const nlohmann::ordered_json verdict =
        parse_verdict_rules(map.child("verdict"), "verdict", c.notes);
    map.finish();

    std::set<Json> measured;  // controllers on a target whose mix a run measures
    for (ClosedLoopRun& run : c.closed_loop) {
      if (run.controller.target != ControllerTarget::kHost)
        run.measures_instruction_mix = measured.insert(run.definition.at("controller")).second;
    }
    Json experiments = Json::array();
    for (const ClosedLoopRun& run : c.closed_loop) {
      experiments.push_back({{"id", run.id}, {"definition", run.definition}});
    }
    Json problem_sets = Json::array(), open_loop = Json::array();
    for (const ProblemSetSpec& p : c.problem_sets) problem_sets.push_back(p.definition);
    for (const OpenLoopRun& r : c.open_loop) open_loop.push_back(r.definition);
    c.resolved = {{"campaign", c.name},
                  {"file", c.file},
                  {schema::config::kSource, yaml_to_json(root)},
                  {schema::config::kClosedLoopRuns, experiments},
                  {schema::config::kProblemSets, problem_sets},
                  {schema::config::kOpenLoopRuns, open_loop},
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
      Scenario scenario;
      if (list[i].IsMap() && list[i]["file"]) {
        YamlMap entry(list[i], path);
        const std::string file =
            (fs::path(file_).parent_path() / entry.require_string("file")).lexically_normal();
        yaml = merged(read_yaml_file(file), entry.child_mapping("set"), entry.child_path("set"));
        entry.finish();
        scenario = parse_scenario_file(yaml, file, path + ".set");
      } else {
        yaml = list[i];
        substitute_parameter_sets(yaml);
        scenario = parse_scenario_at(yaml, path);
      }
      if (catalog_.scenario_yaml.count(scenario.name)) {
        throw ConfigError(path + ".name", "scenario '" + scenario.name + "' is defined twice");
      }
      catalog_.scenario_names.push_back(scenario.name);
      catalog_.scenario_yaml[scenario.name] = yaml;
      catalog_.scenarios[scenario.name] = std::move(scenario);
    }
  }

  void substitute_parameter_sets(YAML::Node yaml) {
    if (yaml.IsMap() && yaml["plant"]) substitute_parameter_set(yaml["plant"], "parameters");
  }

  // A scenario file with the entry's `set:` applied. An error the file has
  // on its own names the file; one that `set:` brought names the campaign
  // file's `set` (the lines of its values are the campaign file's).
  Scenario parse_scenario_file(YAML::Node merged_yaml, const std::string& file,
                               const std::string& set_path) {
    substitute_parameter_sets(merged_yaml);
    try {
      return parse_scenario(merged_yaml, file);
    } catch (const ConfigError&) {
      YAML::Node alone = read_yaml_file(file);
      substitute_parameter_sets(alone);
      parse_scenario(alone, file);  // throws the file's own error
      return parse_scenario_at(merged_yaml, set_path);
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
      if (catalog_.controller_yaml.count(controller.name)) {
        throw ConfigError(path + ".name", "controller '" + controller.name + "' is defined twice");
      }
      catalog_.controller_names.push_back(controller.name);
      catalog_.controller_yaml[controller.name] = {yaml, path};
    }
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

  // Draws replace the uncertainty's kind: a named perturbation cannot also be drawn.
  void check_drawable(const std::string& scenario_name, const std::string& path) const {
    const YAML::Node plant = catalog_.scenario_yaml.at(scenario_name)["plant"];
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
    const std::vector<std::string> scenarios =
        names_list(map, "scenarios", catalog_.scenario_names);
    const std::vector<std::string> controllers =
        names_list(map, "controllers", catalog_.controller_names);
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
    const std::vector<Variant> variants = expand_variants(fields);

    for (const std::string& scenario_name : scenarios) {
      for (const Variant& variant : variants) {
        const auto [scenario_yaml, scenario] = scenario_variant(scenario_name, variant, path);
        for (const std::string& controller_name : controllers) {
          const YAML::Node yaml = controller_variant(controller_name, variant);
          Controller controller;
          try {
            controller = catalog_.controller_for(controller_name, scenario.objective, yaml);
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
            namespace d = schema::definition;
            run.definition = {{d::kKind, "closed_loop"},
                              {d::kExperiment, experiment},
                              {d::kVariant, variant.label},
                              {d::kScenario, yaml_to_json(scenario_yaml)},
                              {d::kController, yaml_to_json(yaml)},
                              {d::kSeed, seed}};
            run.id = "cl-" + schema::definition_hash(run.definition);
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

  // The scenario with the variant's scenario fields set (parsed again), or as read.
  std::pair<YAML::Node, Scenario> scenario_variant(const std::string& name, const Variant& variant,
                                                   const std::string& path) {
    if (!sets_any(variant, Assignment::Target::kScenario)) {
      return {catalog_.scenario_yaml.at(name), catalog_.scenarios.at(name)};
    }
    YAML::Node yaml =
        with_fields(catalog_.scenario_yaml.at(name), variant, Assignment::Target::kScenario);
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
    const YAML::Node& base = catalog_.controller_yaml.at(name).first;
    if (!sets_any(variant, Assignment::Target::kController)) return base;
    YAML::Node yaml = with_fields(base, variant, Assignment::Target::kController);
    substitute_parameter_set(yaml, "model_parameters");
    return yaml;
  }

  std::string file_;
  std::size_t max_runs_;
  std::vector<unsigned> seeds_;
  YAML::Node budget_;
  std::map<std::string, YAML::Node> parameter_sets_;
  CampaignCatalog catalog_;
  std::set<std::string> run_ids_;
};

}  // namespace

Campaign load_campaign(const std::string& filename, std::size_t max_closed_loop_runs) {
  return CampaignLoader(filename, max_closed_loop_runs).load();
}

}  // namespace hst
