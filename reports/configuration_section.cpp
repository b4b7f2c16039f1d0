#include "reports/configuration_section.hpp"

#include <set>
#include <tuple>

#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

namespace r = schema::resolved;

// "w1 1, w2 0, ..., p 2": the weights by their names in the record, the
// input-rate ones only where the term is on (results written before the
// term existed have no such weights).
std::string cost_weights(const Json& cost) {
  if (!cost.is_object()) return "n/a";
  namespace w = r::cost;
  std::vector<std::string> parts;
  for (const char* key : {w::kW1, w::kW2, w::kW3, w::kW4, w::kP}) {
    parts.push_back(std::string(key) + " " + json_text(at(cost, key)));
  }
  const bool input_rate = number(at(cost, w::kWduM)) > 0.0 || number(at(cost, w::kWduP)) > 0.0;
  for (const char* key : {w::kWduM, w::kWduP}) {
    if (input_rate) parts.push_back(std::string(key) + " " + json_text(at(cost, key)));
  }
  return join(parts, ", ") + " (pressure " + json_text(at(cost, w::kPressureTerm)) + " in " +
         json_text(at(cost, w::kPressureUnit)) + ")";
}

std::vector<std::string> controller_row(const ClosedLoopRecord& run, const Json& resolved) {
  const Json& solver = at(resolved, r::kSolver);
  return {run.configuration() + " (" + run.objective + ")",
          json_text(at(resolved, r::kHorizon)),
          fmt_time(number(at(resolved, r::kSamplingTime))),
          json_text(at(resolved, r::kDiscretisation)),
          json_text(at(resolved, r::kEstimatorDiscretisation)),
          cost_weights(at(resolved, r::kCost)),
          json_text(at(solver, r::kSolverName)) + " " + json_text(at(solver, r::kSolverOptions)),
          fmt_time(number(at(resolved, r::kDeadline))),
          json_text(at(resolved, r::kModelParameters))};
}

// The scenario as it ran, and its file as written (its name aside).
std::vector<std::string> scenario_row(const ClosedLoopRecord& run, const Json& resolved) {
  Json written = at(at(run.record, schema::key::kDefinition), schema::definition::kScenario);
  if (written.is_object()) written.erase(schema::definition::kName);
  return {run.scenario,
          fmt(number(at(resolved, r::kDuration))) + " s",
          fmt(number(at(resolved, r::kSettlingTime))) + " s",
          fmt(number(at(resolved, r::kSensorSigmaDp))) + " Pa, " +
              fmt(number(at(resolved, r::kSensorSigmaOmega))) + " rad/s",
          json_text(at(resolved, r::kPlantParameters)),
          json_text(written)};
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
  const Json& config = at(results.manifest, schema::key::kConfig);
  const Json& source = at(config, schema::config::kSource);
  view.source = source.is_null() ? "n/a" : source.dump(2);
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
    c.doc.table({"scenario", "duration", "settling time", "sensor noise (dp, omega_M)",
                 "plant parameters", "as written"},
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
