// The results folder (docs/results.md, names in results/schema.hpp):
// manifest.json, runs/<id>.json and .csv, problem_sets/<id>.json,
// open_loop/<id>.json and .csv, and the flat summaries rebuilt from them.
// Every file is written atomically (a temporary file, then rename), so an
// interrupted campaign leaves whole files or none.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hst {

void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Rows of flat JSON objects as CSV: the first row's keys are the header,
// null is an empty field, strings are quoted when they must be.
std::string to_csv(const std::vector<nlohmann::ordered_json>& rows);

// Where and with what the results were made: git commit, build type,
// compiler, library versions, CPU model, core count, load average, date.
nlohmann::ordered_json provenance();

// Rebuilds summary.csv, open_loop_summary.csv and performance_ratios.csv
// from the run files in `dir`.
void write_summaries(const std::filesystem::path& dir);

// Joins shard folders into `out` (created). Throws ConfigError when the
// shards are of different campaigns or a run appears twice with other content.
void merge_results(const std::vector<std::filesystem::path>& shards,
                   const std::filesystem::path& out);

nlohmann::ordered_json read_json_file(const std::filesystem::path& path);

}  // namespace hst
