#include "reports/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "reports/closed_loop_section.hpp"
#include "reports/gnuplot.hpp"
#include "reports/open_loop_section.hpp"
#include "reports/recommendation_section.hpp"
#include "reports/report_page.hpp"
#include "reports/robustness_section.hpp"
#include "reports/table_one_section.hpp"
#include "reports/timing_section.hpp"
#include "results/schema.hpp"

namespace hst::report {
namespace {

using namespace detail;
namespace fs = std::filesystem;

// ---- 1. Header -------------------------------------------------------------

void header(Context& c) {
  const Json& m = c.results.manifest;
  const Json& p = at(m, "provenance");
  std::set<std::string> parameter_sets;
  for (const ClosedLoopRecord& run : c.results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    if (resolved.is_null()) continue;
    parameter_sets.insert("plant " + json_text(at(resolved, schema::resolved::kPlantParameters)));
    parameter_sets.insert("model " + json_text(at(resolved, schema::resolved::kModelParameters)));
  }
  std::string sets;
  for (const std::string& s : parameter_sets) sets += (sets.empty() ? "" : ", ") + s;
  const Json& v = at(p, "versions");
  const Json& machine = at(p, "machine");
  c.doc.table(
      {"", ""},
      {{"campaign", json_text(at(m, "campaign"))},
       {"status", json_text(at(m, "status"))},
       {"date", json_text(at(p, "date"))},
       {"git commit", json_text(at(p, "git_commit"))},
       {"build", json_text(at(p, "build_type")) + ", " + json_text(at(p, "compiler"))},
       {"machine", json_text(at(machine, "cpu_model")) + ", " + json_text(at(machine, "cores")) +
                       " cores, load average " + fmt(number(at(machine, "load_average_1min"))) +
                       " at start, " + fmt(number(at(m, "load_average_at_end"))) + " at end"},
       {"libraries", "Ipopt " + json_text(at(v, "ipopt")) + ", NLopt " + json_text(at(v, "nlopt")) +
                         ", SUNDIALS " + json_text(at(v, "sundials")) + ", Eigen " +
                         json_text(at(v, "eigen"))},
       {"parameter sets", sets.empty() ? "n/a" : sets},
       {"results", c.results.path.string()}});
  c.doc.note(
      "rostock_like is an assumed parameter set: the test rig's values are not published, so the "
      "figures show the method on a plausible HST, not the rig (docs/parameters.md).");
  for (const std::string& note : c.results.notes) c.doc.note(note);
}

// ---- 7. Failures -------------------------------------------------------------

void failures(Context& c) {
  Rows runs, steps;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.status != schema::status::kOk) {
      runs.push_back({json_text(at(run.record, "id")), run.scenario, run.label(),
                      std::to_string(run.seed), run.status, json_text(at(run.record, "message"))});
    }
    const Json& failures = at(run.record, "solver_failures");
    const long long failed = failures.is_number_integer() ? failures.get<long long>() : 0;
    if (failed > 0) {
      std::map<std::string, int> statuses;
      for (const std::string& s : run.trajectory.texts("solve_status")) {
        if (s != schema::status::kConverged && s != schema::status::kCompleted) ++statuses[s];
      }
      std::string counts;
      for (const auto& [s, n] : statuses)
        counts += (counts.empty() ? "" : ", ") + s + " " + std::to_string(n);
      steps.push_back({run.scenario, run.label(), std::to_string(run.seed), std::to_string(failed),
                       counts, json_text(at(run.record, "first_solver_failure"))});
    }
  }
  for (const Json& ol : c.results.open_loop_runs) {
    if (json_text(at(ol, schema::key::kStatus)) != schema::status::kOk) {
      runs.push_back({json_text(at(ol, "id")),
                      "open loop: " + json_text(at(at(ol, "definition"), "problem_set")),
                      json_text(at(at(at(ol, "definition"), "controller"), "name")), "",
                      json_text(at(ol, "status")), json_text(at(ol, "message"))});
    }
  }
  if (runs.empty()) {
    c.doc.paragraph("Every run finished with status ok.");
  } else {
    c.doc.subsection("Runs that did not finish ok");
    c.doc.begin_details(std::to_string(runs.size()) + " runs");
    c.doc.table({"id", "scenario", "controller", "seed", "status", "message"}, runs);
    c.doc.end_details();
  }
  if (!steps.empty()) {
    c.doc.subsection("Closed-loop steps whose solve was not a success");
    c.doc.paragraph(
        "The controller applied the solver's returned point where it was finite, "
        "otherwise it held the previous input.");
    c.doc.begin_details(std::to_string(steps.size()) + " runs");
    c.doc.table({"scenario", "controller", "seed", "steps", "statuses", "first failure"}, steps);
    c.doc.end_details();
  }
  std::map<std::pair<std::string, std::string>, int> instance_failures;
  for (const Json& ol : c.results.open_loop_runs) {
    for (const Json& row : at(ol, "instances")) {
      if (at(row, "success") != true) {
        ++instance_failures[{json_text(at(at(at(ol, "definition"), "controller"), "name")),
                             json_text(at(row, "status"))}];
      }
    }
  }
  if (!instance_failures.empty()) {
    Rows rows;
    for (const auto& [key, n] : instance_failures) {
      rows.push_back({key.first, key.second, std::to_string(n)});
    }
    c.doc.subsection("Open-loop solves whose status was not a success");
    c.doc.table({"controller", "status", "solves"}, rows);
  }
}

// ---- 8. Configuration --------------------------------------------------------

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

void configuration(Context& c) {
  namespace r = schema::resolved;
  // What each configuration solved, as the runs resolved it (plant draws left out).
  Rows controllers, scenarios, parameters;
  std::set<std::string> seen_controllers, seen_scenarios, seen_sets;
  for (const ClosedLoopRecord& run : c.results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    if (resolved.is_null() || !run.draw().empty()) continue;
    const Json& cost = at(resolved, r::kCost);
    if (seen_controllers.insert(run.configuration() + " " + run.objective).second) {
      const Json& solver = at(resolved, r::kSolver);
      controllers.push_back(
          {run.configuration() + " (" + run.objective + ")", json_text(at(resolved, r::kHorizon)),
           fmt_time(number(at(resolved, r::kSamplingTime))),
           json_text(at(resolved, r::kDiscretisation)),
           json_text(at(resolved, r::kEstimatorDiscretisation)),
           cost.is_object()
               ? "w1 " + json_text(at(cost, "w1")) + ", w2 " + json_text(at(cost, "w2")) + ", w3 " +
                     json_text(at(cost, "w3")) + ", w4 " + json_text(at(cost, "w4")) + ", p " +
                     json_text(at(cost, "p")) + input_rate_weights(cost) + " (pressure " +
                     json_text(at(cost, "pressure_term")) + " in " +
                     json_text(at(cost, "pressure_unit")) + ")"
               : "n/a",
           json_text(at(solver, "name")) + " " + json_text(at(solver, "options")),
           fmt_time(number(at(resolved, r::kDeadline))),
           json_text(at(resolved, r::kModelParameters))});
    }
    const Json& scenario = at(at(run.record, schema::key::kDefinition), "scenario");
    if (seen_scenarios.insert(run.scenario + " " + json_text(at(resolved, r::kPlantParameters)))
            .second) {
      scenarios.push_back(
          {run.scenario, json_text(at(scenario, "duration_s")) + " s",
           json_text(at(scenario, "reference")),
           json_text(at(scenario, "pump_speed_rpm")) + json_text(at(scenario, "pump_speed")),
           json_text(at(scenario, "load_torque")), json_text(at(scenario, "sensor")),
           json_text(at(resolved, r::kPlantParameters))});
    }
    for (const auto& [which, name_key, values_key] :
         {std::tuple{"plant", r::kPlantParameters, r::kPlantParameterValues},
          std::tuple{"model", r::kModelParameters, r::kModelParameterValues}}) {
      const Json& values = at(resolved, values_key);
      const std::string name = json_text(at(resolved, name_key));
      if (!values.is_object() || !seen_sets.insert(name + " " + values.dump()).second) continue;
      std::string text;
      for (const auto& [key, value] : values.items()) {
        text += (text.empty() ? "" : ", ") + key + " " + fmt(number(value), 4);
      }
      parameters.push_back({name, text});
    }
  }
  if (!controllers.empty()) {
    c.doc.subsection("Controllers as they ran");
    c.doc.begin_details(std::to_string(controllers.size()) + " configurations");
    c.doc.table({"configuration", "N", "Ts", "prediction model", "estimator model", "cost weights",
                 "solver and options", "deadline", "model parameters"},
                controllers);
    c.doc.end_details();
    c.doc.subsection("Scenarios");
    c.doc.table({"scenario", "duration", "reference", "pump speed", "load torque", "sensor noise",
                 "plant parameters"},
                scenarios);
    c.doc.subsection("Parameter values");
    c.doc.table({"set", "values (SI units, docs/parameters.md)"}, parameters);
  }
  c.doc.paragraph(
      "The campaign file as it was read, and the run definitions that the run ids "
      "hash, are in the manifest; the file:");
  const Json& config = at(c.results.manifest, "config");
  c.doc.preformatted(config.contains("source") ? at(config, "source").dump(2) : "n/a");
}

const char* kStyle =
    R"(body { font-family: Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1160px; color: #222; }
h1 { border-bottom: 2px solid #444; }
h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; display: block; max-width: 100%; overflow-x: auto; }
td { overflow-wrap: break-word; }
p, li { overflow-wrap: break-word; }
details { margin: 0.5em 0 1.5em; }
@media print { table { display: table; font-size: 0.7em; } body { max-width: none; } }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #eee; }
figure { margin: 1em 0; }
figure svg { max-width: 100%; height: auto; }
figcaption { font-size: 0.9em; color: #555; }
pre { background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 0.8em; }
.note { background: #fff8dc; padding: 0.5em 1em; border-left: 4px solid #e0b000; }
nav a { margin-right: 1em; })";

}  // namespace

namespace detail {

void write_text_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace detail

namespace {

// The page's sections in order: each one's anchor, heading, navigation
// link and writer. The navigation bar and the PDF's outline follow it.
struct Section {
  const char *id, *title, *link;
  void (*write)(Context&);
};
constexpr Section kSections[] = {
    {"verdict", "Verdict", "Verdict", first_screen},
    {"header", "Campaign", "Campaign", header},
    {"recommendation", "Accuracy against compute, and the verdicts", "Accuracy and verdicts",
     write_recommendation},
    {"robustness", "Robustness across plant draws and seeds", "Robustness",
     [](Context& c) { write_robustness(c, collect_robustness(c.results)); }},
    {"closed-loop", "Closed loop", "Closed loop",
     [](Context& c) { write_closed_loop(c, collect_closed_loop(c.results)); }},
    {"timing", "Timing", "Timing", [](Context& c) { write_timing(c, collect_timing(c.results)); }},
    {"open-loop", "Open loop", "Open loop",
     [](Context& c) { write_open_loop(c, collect_open_loop(c.results)); }},
    {"table-i", "Table I: discretisation of the prediction model", "Table I",
     [](Context& c) { write_table_one(c, collect_table_one(c.results)); }},
    {"failures", "Failures", "Failures", failures},
    {"configuration", "Configuration", "Configuration", configuration},
};

}  // namespace

ReportOutcome write_report(const fs::path& results, const ReportOptions& options) {
  if (options.html.empty()) throw std::runtime_error("no HTML file named");
  if (fs::is_directory(options.html)) {
    throw std::runtime_error(options.html.string() + ": is a folder; name the HTML file");
  }
  for (const double target : {options.velocity_target, options.torque_target}) {
    if (!(target > 0.0 && std::isfinite(target))) {
      throw std::runtime_error("the accuracy targets must be positive and finite");
    }
  }
  const ResultsFolder folder = read_results_folder(results);
  ReportOutcome outcome;
  outcome.html = options.html;
  outcome.markdown = fs::path(options.html).replace_extension(".md");
  const std::string stem = fs::path(options.html).stem().string();
  Context c{folder,
            options,
            fs::absolute(options.html).parent_path() / (stem + "_files"),
            stem + "_files",
            {}};
  c.verdicts = verdicts_of(c);
  for (const Section& section : kSections) {
    c.doc.section(section.id, section.title);
    section.write(c);
  }

  const std::string title = "hstbench report: " + json_text(at(folder.manifest, "campaign"));
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
      escape(title) + "</title>\n<style>\n" + kStyle + "\n</style>\n</head>\n<body>\n<h1>" +
      escape(title) + "</h1>\n<nav>";
  for (const Section& section : kSections) {
    html += "<a href=\"#" + std::string(section.id) + "\">" + section.link + "</a>";
  }
  html += "</nav>\n" + c.doc.html() + "</body>\n</html>\n";
  write_text_file(outcome.html, html);
  write_text_file(outcome.markdown, "# " + title + "\n" + c.doc.markdown());
  outcome.figures = c.doc.figures();
  if (!options.pdf.empty()) {
    print_pdf(outcome.html, c.figure_folder / "print.html", options.pdf);
    outcome.pdf = options.pdf;
  }
  return outcome;
}

}  // namespace hst::report
