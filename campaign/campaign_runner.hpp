// Runs a campaign into its results folder: closed-loop runs and problem sets
// first, then the open-loop runs, on a pool of threads. A run's files are
// written when it finishes, the JSON last, so a run counts as done exactly
// when its JSON exists: --resume skips those and loses none. A run that
// fails is recorded with its status and message and the campaign goes on.
#pragma once

#include <atomic>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "experiments/open_loop.hpp"
#include "experiments/runs.hpp"

namespace hst {

struct RunOptions {
  int jobs = 1;
  int shard_index = 1;  // this machine runs shard I of N (1-based)
  int shard_count = 1;
  bool resume = false;
  bool allow_mixed_builds = false;  // resume results made by another build (marked as such)
  bool problem_sets_only = false;   // build every problem set, run nothing else
  // Take the problem sets from this folder's problem_sets/ (a run with
  // problem_sets_only) instead of building them: every shard reuses one build.
  std::filesystem::path prepared_problem_sets{};
  bool live_progress = false;               // one rewritten line (a terminal), else a line per run
  const std::atomic<bool>* stop = nullptr;  // raised by Ctrl-C: finish nothing new
  MakeSolver make_solver = [](const Controller& c) { return c.make_solver(); };
  // Where a controller with a `target:` finds its firmware:
  // <firmware_root>/<target>/embedded/hst_controller_<solver>_<precision>.elf
  // (the target presets' build, scripts/firmware.sh).
  std::filesystem::path firmware_root = "build";
  // The first steps of a controller's first target run replayed under
  // QEMU's exec log for its instruction mix (embedded/host/pil_run.hpp).
  int instruction_mix_steps = 3;
  std::ostream* log = nullptr;  // progress; nothing when null
};

struct CampaignOutcome {
  std::filesystem::path folder;
  int total = 0;    // runs and problem sets of this shard
  int skipped = 0;  // already done (resume)
  int finished = 0;
  int failed = 0;  // finished with a status other than ok
  bool interrupted = false;
};

// Throws ConfigError when the folder cannot be written or is in use by
// another hstbench (results/folder_lock.hpp), when it already holds results
// and `resume` is not set, holds another campaign's results or another
// build's (unless allowed), or is not empty and holds no results. Throws
// ResultsWriteError when a result cannot be written mid-run; the manifest
// then says "failed" if the disk allows, and every run finished before is
// kept for --resume.
CampaignOutcome run_campaign(const Campaign& campaign, const RunOptions& options);

// The hash of what the campaign runs (not of its comments or file name).
std::string campaign_hash(const Campaign& campaign);

// One message per closed-loop run that repeats an earlier one of another
// experiment or variant: the same scenario, seed and controller as they
// resolve (a sweep value equal to a default, a parameter set restated), so
// it would be computed twice and listed as two configurations.
std::vector<std::string> repeated_runs(const Campaign& campaign);

}  // namespace hst
