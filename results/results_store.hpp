// The results folder (docs/results.md, names in results/schema.hpp):
// manifest.json, runs/<id>.json and .csv, problem_sets/<id>.json,
// open_loop/<id>.json and .csv, and the flat summaries rebuilt from them.
// Every file is written atomically (a temporary file, then rename), so an
// interrupted campaign leaves whole files or none.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace hst {

// A result file could not be written (the disk is full, the folder went
// read-only): the campaign cannot record anything more and stops.
struct ResultsWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws ResultsWriteError, leaving neither the file half-written nor its
// temporary behind.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// A record as the file's text: indented, newline-terminated, and bytes that
// are not UTF-8 (a path or a library's message may hold them) replaced by
// U+FFFD rather than failing the write.
std::string json_file_text(const nlohmann::ordered_json& record, int indent = 2);

// Rows of flat JSON objects as CSV: the first row's keys are the header,
// null is an empty field, strings are quoted when they must be.
std::string to_csv(const std::vector<nlohmann::ordered_json>& rows);

// Rebuilds summary.csv, open_loop_summary.csv and performance_ratios.csv
// from the run files in `dir`.
void write_summaries(const std::filesystem::path& dir);

// Throws ConfigError naming the file when it cannot be read or is not JSON.
nlohmann::ordered_json read_json_file(const std::filesystem::path& path);

// A run, problem-set or open-loop record stored as `file`, checked
// (results/record_checks.hpp): throws ConfigError naming the file when it has
// not the shape of one. check_run_record checks a record already parsed.
void check_run_record(const nlohmann::ordered_json& record, const std::filesystem::path& file);
nlohmann::ordered_json read_run_record(const std::filesystem::path& file);

// The folder's manifest.json, checked (results/record_checks.hpp): throws
// ConfigError when it is of the wrong shape or another schema version.
nlohmann::ordered_json read_manifest(const std::filesystem::path& folder);

// Every file directly in `dir` with this extension, sorted; none when `dir`
// is not a folder.
std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir,
                                            const std::string& extension);

}  // namespace hst
