#include "reports/configuration_section.hpp"

#include <set>
#include <tuple>

#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

namespace r = schema::resolved;

// ", w_du_M 1e5, w_du_P 1e5" when the input-rate term is on; results
// written before the term existed have no such weights.
std::string input_rate_weights(const Json& cost) {
  const auto weight = [&](const char* key) {
    return cost.contains(key) ? number(at(cost, key)) : 0.0;
  };
  if (weight("w_du_M") == 0.0 && weight("w_du_P") == 0.0) return "";
  std::string text = ", w_du_M ";
  text += json_text(at(cost, "w_du_M"));
  text += ", w_du_P ";
  text += json_text(at(cost, "w_du_P"));
  return text;
}

std::string cost_weights(const Json& cost) {
  if (!cost.is_object()) return "n/a";
  return "w1 " + json_text(at(cost, "w1")) + ", w2 " + json_text(at(cost, "w2")) + ", w3 " +
         json_text(at(cost, "w3")) + ", w4 " + json_text(at(cost, "w4")) + ", p " +
         json_text(at(cost, "p")) + input_rate_weights(cost) + " (pressure " +
         json_text(at(cost, "pressure_term")) + " in " + json_text(at(cost, "pressure_unit")) + ")";
}

std::vector<std::string> controller_row(const ClosedLoopRecord& run, const Json& resolved) {
  const Json& solver = at(resolved, r::kSolver);
  return {run.configuration() + " (" + run.objective + ")",
          json_text(at(resolved, r::kHorizon)),
          fmt_time(number(at(resolved, r::kSamplingTime))),
          json_text(at(resolved, r::kDiscretisation)),
          json_text(at(resolved, r::kEstimatorDiscretisation)),
          cost_weights(at(resolved, r::kCost)),
          json_text(at(solver, "name")) + " " + json_text(at(solver, "options")),
          fmt_time(number(at(resolved, r::kDeadline))),
          json_text(at(resolved, r::kModelParameters))};
}

std::vector<std::string> scenario_row(const ClosedLoopRecord& run, const Json& resolved) {
  const Json& scenario = at(at(run.record, schema::key::kDefinition), "scenario");
  return {run.scenario,
          json_text(at(scenario, "duration_s")) + " s",
          json_text(at(scenario, "reference")),
          json_text(at(scenario, "pump_speed_rpm")) + json_text(at(scenario, "pump_speed")),
          json_text(at(scenario, "load_torque")),
          json_text(at(scenario, "sensor")),
          json_text(at(resolved, r::kPlantParameters))};
}

}  // namespace

ConfigurationView collect_configuration(const ResultsFolder& results) {
  ConfigurationView view;
  std::set<std::string> seen_controllers, seen_scenarios, seen_sets;
  for (const ClosedLoopRecord& run : results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    if (resolved.is_null() || !run.draw().empty()) continue;
    if (seen_controllers.insert(run.configuration() + " " + run.objective).second) {
      view.controllers.push_back(controller_row(run, resolved));
    }
    if (seen_scenarios.insert(run.scenario + " " + json_text(at(resolved, r::kPlantParameters)))
            .second) {
      view.scenarios.push_back(scenario_row(run, resolved));
    }
    for (const auto& [which, name_key, values_key] :
         {std::tuple{"plant", r::kPlantParameters, r::kPlantParameterValues},
          std::tuple{"model", r::kModelParameters, r::kModelParameterValues}}) {
      const Json& values = at(resolved, values_key);
      const std::string name = json_text(at(resolved, name_key));
      if (!values.is_object() || !seen_sets.insert(name + " " + values.dump()).second) continue;
      std::vector<std::string> parts;
      for (const auto& [key, value] : values.items()) {
        parts.push_back(key + " " + fmt(number(value), 4));
      }
      view.parameters.push_back({name, join(parts, ", ")});
    }
  }
  const Json& config = at(results.manifest, "config");
  view.source = config.contains("source") ? at(config, "source").dump(2) : "n/a";
  return view;
}

void write_configuration(Context& c, const ConfigurationView& view) {
  if (!view.controllers.empty()) {
    c.doc.subsection("Controllers as they ran");
    c.doc.begin_details(std::to_string(view.controllers.size()) + " configurations");
    c.doc.table({"configuration", "N", "Ts", "prediction model", "estimator model", "cost weights",
                 "solver and options", "deadline", "model parameters"},
                view.controllers);
    c.doc.end_details();
    c.doc.subsection("Scenarios");
    c.doc.table({"scenario", "duration", "reference", "pump speed", "load torque", "sensor noise",
                 "plant parameters"},
                view.scenarios);
    c.doc.subsection("Parameter values");
    c.doc.table({"set", "values (SI units, docs/parameters.md)"}, view.parameters);
  }
  c.doc.paragraph(
      "The campaign file as it was read, and the run definitions that the run ids "
      "hash, are in the manifest; the file:");
  c.doc.preformatted(view.source);
}

}  // namespace hst::report::detail
