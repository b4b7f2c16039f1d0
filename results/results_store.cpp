#include "results/results_store.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "core/config_error.hpp"
#include "results/metrics.hpp"
#include "results/record_checks.hpp"
#include "results/record_json.hpp"
#include "results/records.hpp"
#include "results/robustness.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
namespace key = schema::key;
using Json = nlohmann::ordered_json;

std::string csv_field(const Json& value) {
  if (value.is_null()) return "";
  if (!value.is_string()) return value.dump(-1, ' ', false, Json::error_handler_t::replace);
  const std::string text = value.get<std::string>();
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

// One flat row per closed-loop run.
// One flat row per closed-loop run (fields it lacks are empty).
Json summary_row(const Json& run) {
  using schema::at;
  const Json& d = at(run, key::kDefinition);
  Json row = {{key::kId, at(run, key::kId)},
              {"experiment", at(d, "experiment")},
              {"scenario", at(at(d, "scenario"), "name")},
              {"controller", at(at(d, "controller"), "name")},
              {"variant", at(d, "variant")},
              {"solver", at(at(d, "controller"), "solver")},
              {"seed", at(d, "seed")},
              {key::kStatus, at(run, key::kStatus)},
              {key::kMessage, at(run, key::kMessage)},
              {key::kSteps, at(run, key::kSteps)}};
  // Each summary column, empty for a run without a summary (it failed).
  const Json& s = at(run, key::kSummary);
  std::vector<std::string> unread;  // the report names what a summary lacks
  Json summary = record::to_flat_json(record::from_json<record::ClosedLoopSummary>(s, unread));
  for (auto& [column, value] : summary.items()) row[column] = s.is_object() ? value : nullptr;
  row[key::kSolverFailures] = at(run, key::kSolverFailures);
  row[key::kWallTime] = at(run, key::kWallTime);
  return row;
}

// What is wrong with an open-loop row for the summaries, or "": each field
// they read, with its type.
std::string open_loop_row_problem(const Json& row) {
  namespace col = schema::open_loop;
  using schema::at;
  if (!row.is_object()) return "is not an object";
  const std::pair<const char*, bool (Json::*)() const noexcept> required[] = {
      {col::kStart, &Json::is_string},        {col::kInstance, &Json::is_number_integer},
      {col::kSuccess, &Json::is_boolean},     {col::kMedianTime, &Json::is_number},
      {col::kSamplingTime, &Json::is_number}, {col::kStatus, &Json::is_string}};
  for (const auto& [name, is_type] : required) {
    if (!(at(row, name).*is_type)()) return std::string("has no valid '") + name + "'";
  }
  const std::pair<const char*, bool (Json::*)() const noexcept> optional[] = {
      {col::kSuboptimality, &Json::is_number},
      {col::kClaimedConverged, &Json::is_boolean},
      {col::kOutcome, &Json::is_string}};
  for (const auto& [name, is_type] : optional) {
    if (!at(row, name).is_null() && !(at(row, name).*is_type)()) {
      return std::string("has an invalid '") + name + "'";
    }
  }
  return "";
}

// (problem set, start) -> controller -> instance -> row
using OpenLoopTable =
    std::map<std::pair<std::string, std::string>, std::map<std::string, std::map<int, Json>>>;
using ControllerRows = std::map<std::string, std::map<int, Json>>;

OpenLoopTable read_open_loop_rows(const fs::path& dir) {
  namespace col = schema::open_loop;
  OpenLoopTable table;
  for (const fs::path& file : files_in(dir / schema::file::kOpenLoop, ".json")) {
    const Json run = read_run_record(file);
    const Json& definition = run[key::kDefinition];
    const Json& set = schema::at(definition, col::kProblemSet);
    const Json& controller = schema::at(schema::at(definition, col::kController), "name");
    const Json& rows = schema::at(run, key::kInstances);
    if (!set.is_string() || !controller.is_string() || !rows.is_array()) {
      throw ConfigError(file.string(), "damaged: no problem set, controller name or instances");
    }
    for (const Json& row : rows) {
      if (const std::string problem = open_loop_row_problem(row); !problem.empty()) {
        throw ConfigError(file.string(), "damaged: an instance row " + problem);
      }
      table[{set, row[col::kStart]}][controller][row[col::kInstance].get<int>()] = row;
    }
  }
  return table;
}

// One problem set, start and tolerance profile: each controller's summary
// row, and its performance ratio per instance against the fastest solver
// that solved it.
void summarise_profile(const std::string& set, const std::string& start,
                       const schema::ToleranceProfile& profile, const ControllerRows& by_controller,
                       std::vector<Json>& summary, std::vector<Json>& ratios) {
  namespace col = schema::open_loop;
  const auto solved = [&](const Json& row) {
    const Json& suboptimality = schema::at(row, col::kSuboptimality);
    return row[col::kSuccess].get<bool>() && suboptimality.is_number() &&
           suboptimality.get<double>() <= profile.max_suboptimality;
  };
  std::map<int, double> best_time;
  for (const auto& [controller, rows] : by_controller) {
    for (const auto& [instance, row] : rows) {
      if (!solved(row)) continue;
      const double t = row[col::kMedianTime];
      auto [it, inserted] = best_time.emplace(instance, t);
      if (!inserted) it->second = std::min(it->second, t);
    }
  }
  for (const auto& [controller, rows] : by_controller) {
    int successes = 0, claimed = 0, verified = 0, local_minima = 0, premature = 0;
    std::vector<double> times;
    double Ts = 0.0;
    for (const auto& [instance, row] : rows) {
      Ts = row[col::kSamplingTime];
      const bool claim = schema::at(row, col::kClaimedConverged) == true;
      claimed += claim;
      verified += claim && row[col::kStatus] == schema::status::kConverged;
      const Json& outcome = schema::at(row, col::kOutcome);
      local_minima += outcome == "local_minimum";
      premature += outcome == "premature_stop";
      const bool ok = solved(row);
      successes += ok;
      // A failure costs the whole sampling interval: the step is lost.
      const double time = row[col::kMedianTime].get<double>();
      times.push_back(ok ? time : Ts);
      const auto best = best_time.find(instance);
      ratios.push_back({{col::kProblemSet, set},
                        {col::kStart, start},
                        {col::kProfile, profile.name},
                        {col::kController, controller},
                        {col::kInstance, instance},
                        {col::kRatio, ok ? Json(time / best->second) : Json(nullptr)}});
    }
    const double n = static_cast<double>(rows.size());
    const double shift = schema::kGeometricMeanShiftPerSamplingTime * Ts;
    summary.push_back({{col::kProblemSet, set},
                       {col::kStart, start},
                       {col::kProfile, profile.name},
                       {col::kMaxSuboptimality, profile.max_suboptimality},
                       {col::kController, controller},
                       {col::kInstances, rows.size()},
                       {col::kSuccesses, successes},
                       {col::kSuccessRate, successes / n},
                       {col::kShift, shift},
                       {col::kShiftedGeometricMean, shifted_geometric_mean(times, shift)},
                       {col::kClaimed, claimed},
                       {col::kVerified, verified},
                       {col::kCorrectRate, claimed ? Json(double(verified) / claimed) : Json()},
                       {col::kLocalMinima, local_minima},
                       {col::kPrematureStops, premature}});
  }
}

void write_open_loop_summaries(const fs::path& dir) {
  std::vector<Json> summary, ratios;
  for (const auto& [key, by_controller] : read_open_loop_rows(dir)) {
    for (const schema::ToleranceProfile& profile : schema::kToleranceProfiles) {
      summarise_profile(key.first, key.second, profile, by_controller, summary, ratios);
    }
  }
  write_file_atomically(dir / schema::file::kOpenLoopSummary, to_csv(summary));
  write_file_atomically(dir / schema::file::kPerformanceRatios, to_csv(ratios));
}

}  // namespace

std::vector<fs::path> files_in(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == extension) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void write_file_atomically(const fs::path& path, const std::string& content) {
  std::ostringstream suffix;
  suffix << ".tmp." << ::getpid() << "." << std::this_thread::get_id();
  const fs::path temporary = path.string() + suffix.str();
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  if (!error) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) error = std::error_code(errno ? errno : EIO, std::generic_category());
  }
  if (!error) fs::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw ResultsWriteError("cannot write " + path.string() + ": " + error.message());
  }
}

std::string json_file_text(const Json& record, int indent) {
  return record.dump(indent, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string to_csv(const std::vector<Json>& rows) {
  if (rows.empty()) return "";
  std::string csv;
  const auto append_row = [&](const Json& row, bool header) {
    bool first = true;
    for (const auto& [key, value] : row.items()) {
      if (!first) csv += ',';
      csv += header ? key : csv_field(value);
      first = false;
    }
    csv += '\n';
  };
  append_row(rows.front(), true);
  for (const Json& row : rows) append_row(row, false);
  return csv;
}

Json read_json_file(const fs::path& path) {
  std::error_code error;
  const auto status = fs::status(path, error);
  if (!fs::exists(status)) throw ConfigError(path.string(), "no such file");
  if (!fs::is_regular_file(status)) throw ConfigError(path.string(), "is not a regular file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string(), "cannot be read");
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {  // a syntax error, or a number out of double's range
    throw ConfigError(path.string(), std::string("not valid JSON: ") + e.what());
  }
}

void check_run_record(const Json& record, const fs::path& file) {
  const std::string problem = schema::run_record_problem(record, file.stem().string());
  if (!problem.empty()) throw ConfigError(file.string(), problem);
}

Json read_run_record(const fs::path& file) {
  Json record = read_json_file(file);
  check_run_record(record, file);
  return record;
}

Json read_manifest(const fs::path& folder) {
  const fs::path file = folder / schema::file::kManifest;
  Json manifest = read_json_file(file);
  if (const std::string problem = schema::manifest_problem(manifest); !problem.empty()) {
    throw ConfigError(file.string(), problem);
  }
  return manifest;
}

// Written when there is a group of runs to summarise, else removed (a merge
// or a resume may leave none where an earlier run had some).
void write_or_remove(const fs::path& path, const std::string& content) {
  if (content.empty()) {
    fs::remove(path);
  } else {
    write_file_atomically(path, content);
  }
}

void write_robustness_summaries(const fs::path& dir, const std::vector<Json>& records) {
  const record::Robustness tables = robustness_tables(records);
  const auto rows = [](const auto& table) {
    std::vector<Json> out;
    for (const auto& row : table) out.push_back(record::to_json(row));
    return out;
  };
  namespace file = schema::file;
  write_or_remove(dir / file::kRobustnessSummary, to_csv(rows(tables.summary)));
  write_or_remove(dir / file::kRobustnessPairs, to_csv(rows(tables.pairs)));
  write_or_remove(dir / file::kRobustnessSensitivity, to_csv(rows(tables.sensitivity)));
  write_or_remove(dir / file::kRobustnessJson,
                  tables.summary.empty() ? "" : json_file_text(record::to_json(tables), 1));
}

void write_summaries(const fs::path& dir) {
  std::vector<Json> rows, records;
  for (const fs::path& file : files_in(dir / schema::file::kRuns, ".json")) {
    records.push_back(read_run_record(file));
    rows.push_back(summary_row(records.back()));
  }
  write_file_atomically(dir / schema::file::kSummary, to_csv(rows));
  write_robustness_summaries(dir, records);
  write_open_loop_summaries(dir);
}

}  // namespace hst
