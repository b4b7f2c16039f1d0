// `hstbench merge`: the results folders of the shards of one campaign joined
// into one folder, as if the campaign had run unsharded. The set must be
// whole: every shard 1..K once, each of them complete; a partial set is
// merged only when asked, and the manifest (status "partial", the missing
// and unfinished shards) and the report then say so. The merged folder is
// built beside its destination and renamed into place, so a merge that fails
// leaves nothing behind.
#pragma once

#include <filesystem>
#include <vector>

namespace hst {

struct MergeOptions {
  bool allow_partial = false;  // merge with shards missing or unfinished
};

struct MergeOutcome {
  int shards = 0;               // folders merged
  int shard_count = 0;          // K of the campaign's I/K
  std::vector<int> missing;     // shard indices not given
  std::vector<int> unfinished;  // shard indices whose manifest is not complete
  bool partial() const { return !missing.empty() || !unfinished.empty(); }
};

// Throws ConfigError naming the folder or file: shards of different
// campaigns, a folder or shard given twice, shards missing or unfinished
// (unless allowed), a damaged record, the same run with other content in two
// shards, a destination that exists and is not an empty folder, a shard that
// a running hstbench holds.
MergeOutcome merge_results(const std::vector<std::filesystem::path>& shards,
                           const std::filesystem::path& out, const MergeOptions& options = {});

}  // namespace hst
