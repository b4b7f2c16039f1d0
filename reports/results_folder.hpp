// A results folder as the report sees it (docs/results.md), read from its
// files alone: no solver or plant code is linked, so a folder made on any
// machine renders anywhere. Missing optional files become notes, not errors.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/record_checks.hpp"
#include "results/records.hpp"

namespace hst::report {

using Json = nlohmann::ordered_json;

// A CSV file as columns: numbers (NaN where empty or not a number) and the
// text of every field, by column name.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<double> numbers(const std::string& column) const;
  std::vector<std::string> texts(const std::string& column) const;  // empty if no such column
  std::size_t size() const { return rows.size(); }
};

// A JSON value as text: strings as they are, null as "", others dumped.
std::string json_text(const Json& value);

using schema::at;

Table read_csv(const std::filesystem::path& file);

struct ClosedLoopRecord {
  Json record;       // runs/<id>.json
  Table trajectory;  // runs/<id>.csv, empty if the run left none
  // The record's summary, as ClosedLoopSummary defines it; every field
  // absent (NaN) for a run without one, which failed. A field the summary
  // lacks is absent and named in the folder's notes.
  record::ClosedLoopSummary summary;
  bool has_summary = false;
  std::string scenario, controller, variant, experiment, objective, status;
  std::string discretisation;  // of the controller's prediction model (resolved)
  unsigned seed;
  std::string label() const;          // controller [variant]
  std::string configuration() const;  // the label without the draw: what draws share
  std::string draw() const;           // "draw=3", or ""
};

struct ResultsFolder {
  std::filesystem::path path;
  Json manifest;
  std::vector<ClosedLoopRecord> runs;
  std::vector<Json> open_loop_runs;
  Table open_loop_summary, performance_ratios;
  // robustness_summary.json; empty tables without one. A field a row
  // lacks is absent and named in the notes.
  record::Robustness robustness;
  // embedded/TARGET.json (hstbench embedded), by name; a field the file
  // lacks is absent (NaN, "") and named in the notes.
  std::vector<record::EmbeddedTarget> embedded_targets;
  std::vector<std::string> notes;      // what is missing or odd
};

// Throws std::runtime_error for a folder without a readable manifest, or with
// a manifest of the wrong shape or another schema version (results/schema.hpp)
// than this build reads. Run files of the wrong shape and damaged CSV files
// are left out, each with a note.
ResultsFolder read_results_folder(const std::filesystem::path& folder);

}  // namespace hst::report
