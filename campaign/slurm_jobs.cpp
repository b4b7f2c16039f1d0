#include "campaign/slurm_jobs.hpp"

#include <fstream>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "results/results_store.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& path) { return shell_quoted(path.string()); }

// The #SBATCH header every job shares, with `extra` directives (sbatch reads
// them only before the first command).
std::string header(const SlurmOptions& o, const std::string& name, const std::string& log,
                   const std::string& extra = "") {
  std::string text = "#!/bin/bash\n#SBATCH --job-name=" + name + "\n#SBATCH --output=" + log +
                     "\n#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  if (!o.partition.empty()) text += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time_limit.empty()) text += "#SBATCH --time=" + o.time_limit + "\n";
  return text + extra + "set -u\n";
}

// `hstbench run` exits 1 when runs are recorded but not all ok: a finding,
// not a failed job, so the merge still follows.
constexpr const char* kRunStatus =
    "status=$?\n"
    "if [ \"$status\" -gt 1 ]; then exit \"$status\"; fi\n";

// Option values go into #SBATCH lines: no spaces, quotes or line breaks.
void check_word(const std::string& value, const char* option) {
  if (value.find_first_of(" \t\r\n'\"\\$`#") != std::string::npos) {
    throw ConfigError(option, "must be one word without quotes, '$', '#' or '\\'");
  }
}

void write_script(const fs::path& file, const std::string& text) {
  write_file_atomically(file, text);
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

}  // namespace

SlurmJobs write_slurm_jobs(const SlurmOptions& o) {
  if (o.shards < 1 || o.shards > kMaxShards) {
    throw ConfigError("--shards", "must lie in [1, " + std::to_string(kMaxShards) + "]");
  }
  if (o.cpus_per_task < 1 || o.cpus_per_task > 1024) {
    throw ConfigError("--cpus-per-task", "must lie in [1, 1024]");
  }
  check_word(o.partition, "--partition");
  check_word(o.time_limit, "--time");
  const fs::path out = fs::absolute(o.output).lexically_normal();
  if (out.string().find_first_of(" \t\r\n") != std::string::npos) {
    throw ConfigError("--output",
                      "the study's folder must have no spaces in its path: "
                      "the job scripts' #SBATCH lines name it");
  }
  const fs::path campaign = fs::absolute(o.campaign_file).lexically_normal();
  SlurmJobs jobs{out / "slurm", out / "slurm" / "submit.sh", out / "merged"};
  fs::create_directories(jobs.folder);
  const std::string hstbench = quoted(fs::absolute(o.hstbench));
  const std::string cpus = std::to_string(o.cpus_per_task);
  const std::string prepared = quoted(out / "prepared");
  const std::string k = std::to_string(o.shards);

  write_script(jobs.folder / "prepare.sbatch",
               header(o, "hst-prepare", (jobs.folder / "prepare-%j.out").string()) + hstbench +
                   " run " + shell_quoted(campaign) + " --problem-sets-only --resume -j " + cpus +
                   " -o " + prepared + "\n" + kRunStatus);
  write_script(jobs.folder / "shards.sbatch",
               header(o, "hst-shard", (jobs.folder / "shard-%a-%A.out").string(),
                      "#SBATCH --array=1-" + k + "\n") +
                   hstbench + " run " + shell_quoted(campaign) +
                   " --shard \"$SLURM_ARRAY_TASK_ID/" + k + "\" --problem-sets-from " + prepared +
                   " --resume -j " + cpus + " -o " + quoted(out) +
                   "/shard-\"$SLURM_ARRAY_TASK_ID\"\n" + kRunStatus);
  std::string shard_folders;
  for (int i = 1; i <= o.shards; ++i) {
    shard_folders.push_back(' ');  // (+ on a temporary trips gcc 12's -Wrestrict)
    shard_folders.append(quoted(out / ("shard-" + std::to_string(i))));
  }
  write_script(jobs.folder / "merge.sbatch",
               header(o, "hst-merge", (jobs.folder / "merge-%j.out").string()) + hstbench +
                   " merge -o " + quoted(jobs.merged) + shard_folders + "\n");
  const std::string dir = quoted(jobs.folder);
  write_script(jobs.submit,
               "#!/bin/bash\n"
               "# Submits the study: preparation, then the shards, then the merge.\n"
               "set -euo pipefail\n"
               "prepare=$(sbatch --parsable " +
                   dir +
                   "/prepare.sbatch)\n"
                   "shards=$(sbatch --parsable --dependency=afterok:${prepare%%;*} " +
                   dir +
                   "/shards.sbatch)\n"
                   "merge=$(sbatch --parsable --dependency=afterok:${shards%%;*} " +
                   dir +
                   "/merge.sbatch)\n"
                   "echo \"submitted: prepare ${prepare%%;*}, shards ${shards%%;*} (array of " +
                   k + "), merge ${merge%%;*}\"\n");
  return jobs;
}

}  // namespace hst
