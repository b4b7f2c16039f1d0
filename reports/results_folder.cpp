#include "reports/results_folder.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "reports/format.hpp"
#include "results/record_json.hpp"
#include "results/schema.hpp"

namespace hst::report {
namespace {

namespace fs = std::filesystem;

// One CSV record; quoted fields may hold commas and doubled quotes.
std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  return fields;
}

Json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {  // a syntax error, or a number out of double's range
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
}

// A run or open-loop record, checked (results/record_checks.hpp).
Json read_record(const fs::path& file) {
  Json record = read_json(file);
  const std::string problem = schema::run_record_problem(record, file.stem().string());
  if (!problem.empty()) throw std::runtime_error(file.string() + " " + problem);
  return record;
}

std::vector<fs::path> json_files(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::string json_text(const Json& value) {
  return value.is_string() ? value.get<std::string>() : value.is_null() ? "" : value.dump();
}

std::vector<std::string> Table::texts(const std::string& column) const {
  const auto it = std::find(header.begin(), header.end(), column);
  std::vector<std::string> values;
  if (it == header.end()) return values;
  const auto index = static_cast<std::size_t>(it - header.begin());
  for (const auto& row : rows) values.push_back(index < row.size() ? row[index] : "");
  return values;
}

std::vector<double> Table::numbers(const std::string& column) const {
  std::vector<double> values;
  for (const std::string& text : texts(column)) {
    char* end = nullptr;
    const double parsed = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
    values.push_back(!text.empty() && *end == '\0' ? parsed : std::nan(""));
  }
  return values;
}

Table read_csv(const fs::path& file) {
  Table table;
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) return table;
  table.header = split_csv_line(line);
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    table.rows.push_back(split_csv_line(line));
    if (table.rows.back().size() != table.header.size()) {
      throw std::runtime_error(file.string() + ": damaged: line " + std::to_string(number) +
                               " has " + std::to_string(table.rows.back().size()) +
                               " fields, the header " + std::to_string(table.header.size()));
    }
  }
  return table;
}

std::string ClosedLoopRecord::label() const {
  return variant.empty() ? controller : controller + " [" + variant + "]";
}

std::string ClosedLoopRecord::configuration() const {
  const std::string rest = schema::split_draw(variant).first;
  return rest.empty() ? controller : controller + " [" + rest + "]";
}

std::string ClosedLoopRecord::draw() const { return schema::split_draw(variant).second; }

namespace {

// The manifest, checked, and the notes its status and provenance call for.
void read_manifest(ResultsFolder& r) {
  const fs::path file = r.path / schema::file::kManifest;
  if (!fs::is_regular_file(file)) {
    throw std::runtime_error(r.path.string() + ": not a results folder (no manifest.json)");
  }
  r.manifest = read_json(file);
  if (const std::string problem = schema::manifest_problem(r.manifest); !problem.empty()) {
    throw std::runtime_error(file.string() + " " + problem);
  }
  const std::string status = r.manifest[schema::key::kStatus];
  if (status != schema::status::kComplete) {
    r.notes.push_back("The campaign did not finish (manifest status '" + status +
                      "'): this report shows the runs that did.");
  }
  const Json& missing = at(r.manifest, schema::key::kMissingShards);
  const Json& unfinished = at(r.manifest, schema::key::kUnfinishedShards);
  if (!missing.empty() || !unfinished.empty()) {
    r.notes.push_back("A partial merge: shards " + json_text(missing) + " are missing and " +
                      json_text(unfinished) +
                      " did not finish; every figure and table lacks their runs.");
  }
  if (at(r.manifest, schema::key::kMixedBuilds) == true) {
    r.notes.push_back(
        "The runs were made by more than one build of hstbench (a resume or a merge across "
        "builds; each run file names its build): timings and results may not be comparable.");
  }
}

// A closed-loop run's fields from its record, and its trajectory beside it.
ClosedLoopRecord closed_loop_record(Json record, const fs::path& file,
                                    std::vector<std::string>& notes) {
  ClosedLoopRecord run;
  run.record = std::move(record);
  const Json& d = at(run.record, schema::key::kDefinition);
  const Json& resolved = at(run.record, schema::key::kResolved);
  namespace def = schema::definition;
  run.scenario = json_text(at(at(d, def::kScenario), def::kName));
  run.controller = json_text(at(at(d, def::kController), def::kName));
  run.variant = json_text(at(d, def::kVariant));
  run.experiment = json_text(at(d, def::kExperiment));
  // A run file without a resolved block: velocity.
  run.objective = json_text(at(resolved, schema::resolved::kObjective));
  if (run.objective.empty()) run.objective = "velocity";
  run.discretisation = json_text(at(resolved, schema::resolved::kDiscretisation));
  run.status = json_text(at(run.record, schema::key::kStatus));
  const Json& summary = at(run.record, schema::key::kSummary);
  run.has_summary = summary.is_object();
  std::vector<std::string> problems;
  run.summary = record::from_json<record::ClosedLoopSummary>(summary, problems);
  if (run.has_summary && !problems.empty()) {
    notes.push_back("Run " + json_text(at(run.record, schema::key::kId)) + ": summary." +
                    detail::join(problems, ", summary.") +
                    "; the report reads those figures as absent.");
  }
  const Json& seed = at(d, def::kSeed);
  run.seed = seed.is_number_unsigned() ? seed.get<unsigned>() : 0u;
  fs::path csv = file;
  csv.replace_extension(".csv");
  if (fs::is_regular_file(csv)) {
    try {
      run.trajectory = read_csv(csv);
    } catch (const std::runtime_error& e) {
      notes.push_back(std::string("Left a trajectory out of the figures: ") + e.what());
    }
  } else if (run.status != schema::status::kFailed) {
    notes.push_back("Run " + json_text(at(run.record, schema::key::kId)) + " (" + run.scenario +
                    " / " + run.label() +
                    ") has no trajectory file; it is left out of the figures.");
  }
  return run;
}

// The closed-loop runs in the campaign's order (the manifest lists the runs
// as the file has them), so that scenarios and controllers appear as the
// user wrote them.
void read_closed_loop_runs(ResultsFolder& r) {
  for (const fs::path& file : json_files(r.path / schema::file::kRuns)) {
    try {
      r.runs.push_back(closed_loop_record(read_record(file), file, r.notes));
    } catch (const std::exception& e) {
      r.notes.push_back(std::string("Skipped an unreadable run file: ") + e.what());
    }
  }
  std::map<std::string, std::size_t> position;
  const Json& listed = at(at(r.manifest, schema::key::kConfig), schema::config::kClosedLoopRuns);
  for (std::size_t i = 0; listed.is_array() && i < listed.size(); ++i) {
    position.emplace(json_text(at(listed[i], schema::key::kId)), i);
  }
  const auto order = [&](const ClosedLoopRecord& run) {
    const auto it = position.find(json_text(at(run.record, schema::key::kId)));
    return it == position.end() ? position.size() : it->second;
  };
  std::stable_sort(r.runs.begin(), r.runs.end(),
                   [&](const auto& a, const auto& b) { return order(a) < order(b); });
}

// The open-loop records and their summaries.
void read_open_loop(ResultsFolder& r) {
  for (const fs::path& file : json_files(r.path / schema::file::kOpenLoop)) {
    try {
      r.open_loop_runs.push_back(read_record(file));
    } catch (const std::exception& e) {
      r.notes.push_back(std::string("Skipped an unreadable open-loop file: ") + e.what());
    }
  }
  if (fs::is_regular_file(r.path / schema::file::kOpenLoopSummary)) {
    try {
      r.open_loop_summary = read_csv(r.path / schema::file::kOpenLoopSummary);
      r.performance_ratios = read_csv(r.path / schema::file::kPerformanceRatios);
    } catch (const std::runtime_error& e) {
      r.open_loop_summary = {};
      r.performance_ratios = {};
      r.notes.push_back(std::string("The open-loop summaries are not shown: ") + e.what());
    }
  } else if (!r.open_loop_runs.empty()) {
    r.notes.push_back("open_loop_summary.csv is missing: the open-loop summaries are not shown.");
  }
}

void read_robustness(ResultsFolder& r) {
  const fs::path file = r.path / schema::file::kRobustnessJson;
  if (!fs::is_regular_file(file)) return;
  try {
    const Json tables = read_json(file);
    if (!tables.is_object()) throw std::runtime_error("not a JSON object");
    std::vector<std::string> problems;
    r.robustness = record::from_json<record::Robustness>(tables, problems);
    if (!problems.empty()) {
      r.notes.push_back(file.string() + " is not as hstbench writes it (" +
                        detail::join(problems, "; ") + "): those figures read n/a.");
    }
  } catch (const std::runtime_error& e) {
    r.notes.push_back(std::string("The robustness statistics are not shown: ") + e.what());
  }
}

// embedded/*.json of `hstbench embedded`, in name order (cortex-m4f first).
void read_embedded_targets(ResultsFolder& r) {
  if (!fs::is_directory(r.path / "embedded")) return;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(r.path / "embedded")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    try {
      const Json target = read_json(file);
      if (!target.is_object() || !target.contains("configurations")) {
        throw std::runtime_error(file.string() + ": not a target run's summary");
      }
      std::vector<std::string> problems;
      r.embedded_targets.push_back(record::from_json<record::EmbeddedTarget>(target, problems));
      if (!problems.empty()) {
        r.notes.push_back(file.string() + " is not as hstbench embedded writes it (" +
                          detail::join(problems, "; ") + "): those figures read n/a.");
      }
    } catch (const std::runtime_error& e) {
      r.notes.push_back(std::string("An embedded target is not shown: ") + e.what());
    }
  }
}

}  // namespace

ResultsFolder read_results_folder(const fs::path& folder) {
  ResultsFolder r;
  r.path = folder;
  read_manifest(r);
  read_closed_loop_runs(r);
  read_open_loop(r);
  read_robustness(r);
  read_embedded_targets(r);
  if (r.runs.empty()) r.notes.push_back("The folder holds no closed-loop runs.");
  return r;
}

}  // namespace hst::report
