#include "config/problem_set_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "config/instance_file.hpp"
#include "config/yaml_map.hpp"
#include "results/run_identity.hpp"
#include "results/schema.hpp"

namespace hst {

using Json = nlohmann::ordered_json;

Json to_json(const ProblemSet& set) {
  Json instances = Json::array();
  for (const ProblemInstance& p : set.instances) {
    instances.push_back(
        {{"source", p.source},
         {"best_known_cost",
          std::isfinite(p.best_known_cost) ? Json(p.best_known_cost) : Json(nullptr)},
         {"best_known_by", p.best_known_by},
         {"instance", to_instance_json(p.definition, p.warm_start)}});
  }
  return {{"name", set.name}, {"instances", instances}};
}

ProblemSet problem_set_from_json(const nlohmann::json& json, const std::string& path) {
  ProblemSet set;
  try {
    set.name = json.at("name").get<std::string>();
    const nlohmann::json& list = json.at("instances");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const nlohmann::json& entry = list[i];
      const std::string where = path + ": instances[" + std::to_string(i) + "]";
      OcpInstance parsed;
      try {
        parsed = parse_instance(YAML::Load(entry.at("instance").dump()));
      } catch (const ConfigError& e) {
        throw ConfigError(where + ".instance", e.what());
      }
      const nlohmann::json& best = entry.at("best_known_cost");
      set.instances.push_back(
          {entry.at("source").get<std::string>(), parsed.definition, parsed.initial_guess,
           best.is_null() ? std::numeric_limits<double>::infinity() : best.get<double>(),
           entry.at("best_known_by").get<std::string>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path, std::string("not a problem set: ") + e.what());
  }
  return set;
}

ProblemSet load_problem_set_file(const std::string& filename) {
  std::ifstream in(filename);
  if (!in) throw ConfigError(filename, "cannot open");
  try {
    const nlohmann::json json = nlohmann::json::parse(in);
    return problem_set_from_json(json.contains("problem_set") ? json["problem_set"] : json,
                                 filename);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number out of range
    throw ConfigError(filename, std::string("not valid JSON: ") + e.what());
  }
}

namespace {

namespace fs = std::filesystem;

constexpr int kMaxRepeats = 1000;
constexpr int kMaxRandomProblems = 100000;

ProblemSetSpec parse_problem_set(const YAML::Node& node, const std::string& path,
                                 const CampaignCatalog& catalog) {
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
    const std::vector<std::string> scenarios = names_list(h, "scenarios", catalog.scenario_names);
    const std::string controller = h.require_string("controller");
    if (!catalog.controller_yaml.count(controller)) {
      h.fail("controller", "unknown controller '" + shortened(controller) + "'");
    }
    p.every = h.get_int("every", p.every);
    if (p.every < 1) h.fail("every", "must be at least 1");
    p.seed = static_cast<unsigned>(h.get_int_in("seed", 1, 0, kMaxSeed));
    h.finish();
    Json sources = Json::array();
    for (const std::string& name : scenarios) {
      p.scenarios.push_back(catalog.scenarios.at(name));
      p.controllers.push_back(catalog.controller_for(controller,
                                                     catalog.scenarios.at(name).objective,
                                                     catalog.controller_yaml.at(controller).first));
      sources.push_back(yaml_to_json(catalog.scenario_yaml.at(name)));
    }
    set.harvest = std::move(p);
    set.definition["harvest_scenarios"] = sources;
    set.definition["harvest_controller"] =
        yaml_to_json(catalog.controller_yaml.at(controller).first);
  } else {
    set.file =
        (fs::path(catalog.file).parent_path() / map.require_string("file")).lexically_normal();
    if (!fs::is_regular_file(set.file)) map.fail("file", "no such file: " + set.file);
  }
  Json spec = yaml_to_json(node);
  set.definition["name"] = set.name;
  set.definition["spec"] = spec;
  set.id = "ps-" + schema::definition_hash(set.definition);
  map.finish();
  return set;
}

}  // namespace

void parse_open_loop(YamlMap& root, const CampaignCatalog& catalog, Campaign& c) {
  if (!root.has("open_loop")) return;
  YamlMap map(root.child("open_loop"), "open_loop");
  const int repeats = map.get_int_in("repeats", 5, 1, kMaxRepeats);
  const std::vector<std::string> controllers =
      names_list(map, "controllers", catalog.controller_names);
  const YAML::Node list = map.child("problem_sets");
  if (!list.IsSequence() || list.size() == 0) {
    map.fail("problem_sets", "expected a non-empty list of problem sets");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    c.problem_sets.push_back(
        parse_problem_set(list[i], "open_loop.problem_sets[" + std::to_string(i) + "]", catalog));
  }
  map.finish();
  for (const ProblemSetSpec& set : c.problem_sets) {
    for (const std::string& name : controllers) {
      const YAML::Node& yaml = catalog.controller_yaml.at(name).first;
      OpenLoopRun run;
      run.problem_set_id = set.id;
      run.problem_set = set.name;
      run.controller = catalog.controller_for(name, Objective::kVelocity, yaml);
      run.repeats = repeats;
      namespace d = schema::definition;
      run.definition = {{d::kKind, "open_loop"},
                        {d::kProblemSet, set.name},
                        {"problem_set_id", set.id},
                        {d::kController, yaml_to_json(yaml)},
                        {"repeats", repeats}};
      run.id = "ol-" + schema::definition_hash(run.definition);
      c.open_loop.push_back(std::move(run));
    }
  }
}

}  // namespace hst
