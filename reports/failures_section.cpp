#include "reports/failures_section.hpp"

#include <map>

#include "results/record_json.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

// "max_iterations 3, numerical_error 1": the statuses of the run's steps
// that were no success.
std::string failed_statuses(const ClosedLoopRecord& run) {
  std::map<std::string, int> statuses;
  for (const std::string& s : run.trajectory.texts(schema::trajectory::kSolveStatus)) {
    if (s != schema::status::kConverged && s != schema::status::kCompleted) ++statuses[s];
  }
  std::vector<std::string> counts;
  for (const auto& [s, n] : statuses) counts.push_back(s + " " + std::to_string(n));
  return join(counts, ", ");
}

// The rows of an open-loop record as their record reads them (a row the
// summaries cannot read is named in the folder's notes already).
std::vector<record::OpenLoopRow> open_loop_rows(const Json& run) {
  std::vector<record::OpenLoopRow> rows;
  std::vector<std::string> unread;
  const Json& instances = at(run, schema::key::kInstances);
  for (std::size_t i = 0; instances.is_array() && i < instances.size(); ++i) {
    rows.push_back(record::from_json<record::OpenLoopRow>(instances[i], unread));
  }
  return rows;
}

std::string open_loop_controller(const Json& run) {
  namespace d = schema::definition;
  return json_text(at(at(at(run, schema::key::kDefinition), d::kController), d::kName));
}

}  // namespace

FailuresView collect_failures(const ResultsFolder& results) {
  namespace key = schema::key;
  FailuresView view;
  for (const ClosedLoopRecord& run : results.runs) {
    if (run.status != schema::status::kOk) {
      view.runs.push_back({json_text(at(run.record, key::kId)), run.scenario, run.label(),
                           std::to_string(run.seed), run.status,
                           json_text(at(run.record, key::kMessage))});
    }
    const Json& failures = at(run.record, key::kSolverFailures);
    const long long failed = failures.is_number_integer() ? failures.get<long long>() : 0;
    if (failed > 0) {
      view.steps.push_back({run.scenario, run.label(), std::to_string(run.seed),
                            std::to_string(failed), failed_statuses(run),
                            json_text(at(run.record, key::kFirstSolverFailure))});
    }
  }
  std::map<std::pair<std::string, std::string>, int> instance_failures;
  for (const Json& ol : results.open_loop_runs) {
    if (json_text(at(ol, key::kStatus)) != schema::status::kOk) {
      view.runs.push_back(
          {json_text(at(ol, key::kId)),
           "open loop: " + json_text(at(at(ol, key::kDefinition), schema::definition::kProblemSet)),
           open_loop_controller(ol), "", json_text(at(ol, key::kStatus)),
           json_text(at(ol, key::kMessage))});
    }
    for (const record::OpenLoopRow& row : open_loop_rows(ol)) {
      if (!row.success) ++instance_failures[{open_loop_controller(ol), row.status}];
    }
  }
  for (const auto& [key, n] : instance_failures) {
    view.instance_failures.push_back({key.first, key.second, std::to_string(n)});
  }
  return view;
}

void write_failures(Context& c, const FailuresView& view) {
  if (view.runs.empty()) {
    c.doc.paragraph("Every run finished with status ok.");
  } else {
    c.doc.subsection("Runs that did not finish ok");
    c.doc.begin_details(std::to_string(view.runs.size()) + " runs");
    c.doc.table({"id", "scenario", "controller", "seed", "status", "message"}, view.runs);
    c.doc.end_details();
  }
  if (!view.steps.empty()) {
    c.doc.subsection("Closed-loop steps whose solve was not a success");
    c.doc.paragraph(
        "The controller applied the solver's returned point where it was finite, "
        "otherwise it held the previous input.");
    c.doc.begin_details(std::to_string(view.steps.size()) + " runs");
    c.doc.table({"scenario", "controller", "seed", "steps", "statuses", "first failure"},
                view.steps);
    c.doc.end_details();
  }
  if (!view.instance_failures.empty()) {
    c.doc.subsection("Open-loop solves whose status was not a success");
    c.doc.table({"controller", "status", "solves"}, view.instance_failures);
  }
}

}  // namespace hst::report::detail
