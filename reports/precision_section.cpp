#include "reports/precision_section.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "reports/run_fields.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

namespace r = schema::resolved;
namespace d = schema::definition;

const Json& solver_options(const ClosedLoopRecord& run) {
  return at(at(at(run.record, schema::key::kResolved), r::kSolver), r::kSolverOptions);
}

bool is_single(const ClosedLoopRecord& run) {
  return json_text(at(solver_options(run), r::kPrecision)) == r::kSinglePrecision;
}

// `object` without its key `name`, where it is an object.
Json without(Json object, const char* name) {
  if (object.is_object()) object.erase(name);
  return object;
}

// What a run's twin in the other precision shares with it: everything but
// the precision. The scenario as run, the seed, the controller as written
// (its name aside) and as resolved (every default applied: horizon,
// discretisation, solver options); not the experiment or the variant's
// label, which a sweep over `options.precision` sets apart.
std::string twin_key(const ClosedLoopRecord& run) {
  const Json& definition = at(run.record, schema::key::kDefinition);
  Json controller = without(at(definition, d::kController), d::kName);
  // The controller file's options block has the solver's option names.
  if (controller.is_object() && controller.contains(r::kSolverOptions)) {
    Json& options = controller[r::kSolverOptions];
    options = without(options, r::kPrecision);
    if (options.empty()) controller.erase(r::kSolverOptions);  // as if not written
  }
  Json resolved = at(run.record, schema::key::kResolved);
  if (resolved.is_object() && resolved.contains(r::kSolver)) {
    resolved[r::kSolver][r::kSolverOptions] = without(solver_options(run), r::kPrecision);
  }
  return run.scenario + "|" + at(definition, d::kScenario).dump() + "|" + controller.dump() + "|" +
         resolved.dump() + "|" + std::to_string(run.seed);
}

struct PairSums {
  std::string scenario, single, in_double;
  int runs = 0, not_ok_single = 0, not_ok_double = 0;
  double cost_single = 0, cost_double = 0, error_single = 0, error_double = 0;
  std::vector<double> suboptimality_median;
  double suboptimality_p95 = 0;
};

void add(PairSums& p, const ClosedLoopRecord& s, const ClosedLoopRecord& d) {
  ++p.runs;
  p.not_ok_single += s.status != schema::status::kOk;
  p.not_ok_double += d.status != schema::status::kOk;
  p.cost_single += s.summary.closed_loop_cost;
  p.cost_double += d.summary.closed_loop_cost;
  p.error_single += s.summary.rms_error_settled;
  p.error_double += d.summary.rms_error_settled;
  p.suboptimality_median.push_back(s.summary.suboptimality_median);
  p.suboptimality_p95 = std::max(p.suboptimality_p95, s.summary.suboptimality_p95);
}

std::vector<std::string> row(const PairSums& p) {
  std::vector<double> m = p.suboptimality_median;
  std::sort(m.begin(), m.end());
  const std::size_t k = m.size() / 2;
  const double median_of_medians = m.size() % 2 ? m[k] : 0.5 * (m[k - 1] + m[k]);
  const double n = p.runs;
  const auto relative = [](double a, double b) { return percent((a - b) / std::abs(b)); };
  return {p.scenario,
          p.single + " / " + p.in_double,
          std::to_string(p.runs),
          fmt(p.cost_single / n) + " / " + fmt(p.cost_double / n),
          relative(p.cost_single, p.cost_double),
          fmt(p.error_single / n) + " / " + fmt(p.error_double / n),
          relative(p.error_single, p.error_double),
          std::to_string(p.not_ok_single) + " / " + std::to_string(p.not_ok_double),
          fmt(median_of_medians, 2) + ", " + fmt(p.suboptimality_p95, 2)};
}

}  // namespace

PrecisionView collect_precision(const ResultsFolder& results) {
  std::map<std::string, const ClosedLoopRecord*> in_double;
  for (const ClosedLoopRecord& run : results.runs) {
    if (!is_single(run)) in_double[twin_key(run)] = &run;
  }
  std::map<std::string, PairSums> pairs;  // by scenario and labels
  std::vector<std::string> order;
  for (const ClosedLoopRecord& run : results.runs) {
    if (!is_single(run)) continue;
    const auto twin = in_double.find(twin_key(run));
    if (twin == in_double.end()) continue;
    const std::string key = run.scenario + "|" + run.label() + "|" + twin->second->label();
    if (!pairs.count(key)) order.push_back(key);
    PairSums& p = pairs[key];
    p.scenario = run.scenario;
    p.single = run.label();
    p.in_double = twin->second->label();
    add(p, run, *twin->second);
  }
  PrecisionView view;
  for (const std::string& key : order) view.pairs.push_back(row(pairs[key]));
  return view;
}

void write_precision(Context& c, const PrecisionView& view) {
  if (view.pairs.empty()) {
    c.doc.paragraph("No configuration runs in single precision beside its twin in double.");
    return;
  }
  c.doc.paragraph(
      "Each configuration with `precision: single` beside its twin in double (the same "
      "solver, options and runs): means over the runs both share, single / double. The "
      "suboptimality is single's against the double optimum J* at each step after settling: "
      "the median of the runs' medians, and the largest 95th percentile. The embedded targets "
      "below give the same solvers' cost on a controller.");
  c.doc.table(
      {"scenario", "configurations", "runs", "closed-loop cost", "single vs double",
       "RMS error settled", "single vs double", "runs not ok", "suboptimality (median, p95)"},
      view.pairs);
}

}  // namespace hst::report::detail
