#include "config/problem_set_file.hpp"

#include <cmath>
#include <fstream>

#include "config/instance_file.hpp"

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

}  // namespace hst
