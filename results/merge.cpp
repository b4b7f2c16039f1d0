#include "results/merge.hpp"

#include <unistd.h>

#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "core/config_error.hpp"
#include "results/folder_lock.hpp"
#include "results/output_path.hpp"
#include "results/provenance.hpp"
#include "results/record_checks.hpp"
#include "results/results_store.hpp"
#include "results/schema.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
namespace key = schema::key;
using Json = nlohmann::ordered_json;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), "cannot open");
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string list(const std::vector<int>& indices, int count) {
  std::string text;
  for (int i : indices) text += (text.empty() ? "" : ", ") + std::to_string(i);
  return text + " of " + std::to_string(count);
}

struct Shard {
  fs::path folder;
  Json manifest;
  int index = 1, count = 1;
};

// Copies one shard's record files into `out`, checking each.
void copy_records(const Shard& shard, const fs::path& out) {
  for (const char* sub :
       {schema::file::kRuns, schema::file::kProblemSets, schema::file::kOpenLoop}) {
    for (const char* extension : {".json", ".csv"}) {
      for (const fs::path& file : files_in(shard.folder / sub, extension)) {
        const std::string content = slurp(file);
        if (file.extension() == ".json") {
          try {
            check_run_record(Json::parse(content), file);
          } catch (const Json::exception& e) {
            throw ConfigError(file.string(), std::string("not valid JSON: ") + e.what());
          }
        }
        const fs::path target = out / sub / file.filename();
        // Every shard builds the problem sets it needs; they may differ in timing only.
        if (fs::exists(target) && sub != std::string(schema::file::kProblemSets)) {
          if (slurp(target) != content) {
            throw ConfigError(file.string(), "differs from the same run in another shard");
          }
          continue;
        }
        write_file_atomically(target, content);
      }
    }
  }
}

// The shards, each checked against those read before: one campaign, one
// shard count, each index once. Each is locked (shared) while it is merged.
std::vector<Shard> read_shards(const std::vector<fs::path>& folders,
                               std::vector<std::unique_ptr<FolderLock>>& locks) {
  std::vector<Shard> shards;
  std::set<fs::path> seen;
  for (const fs::path& folder : folders) {
    if (!fs::is_directory(folder)) throw ConfigError(folder.string(), "is not a folder");
    if (!seen.insert(fs::weakly_canonical(folder)).second) {
      throw ConfigError(folder.string(), "is given twice");
    }
    locks.push_back(std::make_unique<FolderLock>(folder, FolderLock::Mode::kShared));
    Shard s{folder, read_manifest(folder)};
    if (!s.manifest[key::kShard].is_null()) {
      s.index = s.manifest[key::kShard]["index"];
      s.count = s.manifest[key::kShard]["count"];
    }
    if (!shards.empty()) {
      const Json& first = shards.front().manifest;
      if (s.manifest[key::kConfigHash] != first[key::kConfigHash]) {
        throw ConfigError(folder.string(), "is a shard of another campaign (config hash " +
                                               s.manifest[key::kConfigHash].get<std::string>() +
                                               ", expected " +
                                               first[key::kConfigHash].get<std::string>() + ")");
      }
      // The runs' hash leaves the verdict's rules out; the report reads them.
      const auto rules = [](const Json& m) {
        return schema::at(schema::at(m, key::kConfig), key::kVerdict);
      };
      if (rules(s.manifest) != rules(first)) {
        throw ConfigError(folder.string(), "is a shard with other verdict rules (" +
                                               rules(s.manifest).dump() + ", expected " +
                                               rules(first).dump() + ")");
      }
      if (s.count != shards.front().count) {
        throw ConfigError(folder.string(), "is shard " + std::to_string(s.index) + "/" +
                                               std::to_string(s.count) + ", the others are of " +
                                               std::to_string(shards.front().count));
      }
    }
    for (const Shard& other : shards) {
      if (other.index == s.index) {
        throw ConfigError(folder.string(), "is shard " + std::to_string(s.index) + "/" +
                                               std::to_string(s.count) + " again (also " +
                                               other.folder.string() + ")");
      }
    }
    shards.push_back(std::move(s));
  }
  return shards;
}

// Which shards are missing and which did not finish; an error unless a
// partial merge is allowed.
MergeOutcome shard_coverage(const std::vector<Shard>& shards, const MergeOptions& options) {
  MergeOutcome outcome;
  outcome.shards = static_cast<int>(shards.size());
  outcome.shard_count = shards.front().count;
  std::vector<bool> given(outcome.shard_count + 1, false);
  for (const Shard& s : shards) {
    given[s.index] = true;
    if (s.manifest[key::kStatus] != schema::status::kComplete) {
      outcome.unfinished.push_back(s.index);
    }
  }
  for (int i = 1; i <= outcome.shard_count; ++i) {
    if (!given[i]) outcome.missing.push_back(i);
  }
  if (options.allow_partial) return outcome;
  const std::string advice =
      "; pass --allow-partial to merge what there is (the manifest and the report then say so)";
  if (!outcome.missing.empty()) {
    throw ConfigError(
        "merge", "shard " + list(outcome.missing, outcome.shard_count) + " is missing" + advice);
  }
  if (!outcome.unfinished.empty()) {
    throw ConfigError("merge", "shard " + list(outcome.unfinished, outcome.shard_count) +
                                   " did not finish (its manifest is not complete)" + advice);
  }
  return outcome;
}

// Every shard's records into `staging`, with the merged manifest and the
// summaries.
void write_merged(const std::vector<Shard>& shards, const MergeOutcome& outcome,
                  const fs::path& staging) {
  Json manifest = shards.front().manifest;
  Json merged_from = Json::array();
  bool mixed_builds = false;
  for (const Shard& s : shards) {
    copy_records(s, staging);
    merged_from.push_back({{"folder", s.folder.string()},
                           {key::kShard, s.manifest[key::kShard]},
                           {key::kStatus, s.manifest[key::kStatus]},
                           {key::kProvenance, s.manifest[key::kProvenance]}});
    mixed_builds |= !same_build(s.manifest[key::kProvenance], manifest[key::kProvenance]);
  }
  manifest[key::kShard] = nullptr;
  manifest[key::kStatus] = outcome.partial() ? schema::status::kPartial : schema::status::kComplete;
  manifest[key::kMergedFrom] = merged_from;
  if (outcome.partial()) {
    manifest[key::kMissingShards] = outcome.missing;
    manifest[key::kUnfinishedShards] = outcome.unfinished;
  }
  if (mixed_builds) manifest[key::kMixedBuilds] = true;
  write_file_atomically(staging / schema::file::kManifest, json_file_text(manifest, 2));
  write_summaries(staging);
}

}  // namespace

MergeOutcome merge_results(const std::vector<fs::path>& folders, const fs::path& out,
                           const MergeOptions& options) {
  if (folders.empty()) throw ConfigError("merge", "no shard folders given");
  check_output_path(out, OutputKind::kFolder);
  std::vector<std::unique_ptr<FolderLock>> locks;  // no shard changes while it is merged
  const std::vector<Shard> shards = read_shards(folders, locks);
  const MergeOutcome outcome = shard_coverage(shards, options);

  // Written beside the output and renamed into place: no half-merged folder.
  std::error_code error;
  if (fs::exists(out, error) && !(fs::is_directory(out, error) && fs::is_empty(out, error))) {
    throw ConfigError(out.string(), "exists and is not an empty folder");
  }
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::string staging_name = out.filename().string();
  staging_name.insert(0, 1, '.').append(".merging.").append(std::to_string(::getpid()));
  const fs::path staging = parent / staging_name;
  try {
    fs::create_directories(parent);
    fs::remove_all(staging);
    write_merged(shards, outcome, staging);
    fs::rename(staging, out);
  } catch (...) {
    fs::remove_all(staging, error);
    throw;
  }
  return outcome;
}

}  // namespace hst
