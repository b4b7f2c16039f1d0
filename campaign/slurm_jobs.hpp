// A sharded study as Slurm jobs (docs/usage.md, "Running on a Slurm cluster"): a
// preparation job that builds the open-loop problem sets once, an array job
// with one task per shard (`run --shard I/K`, reusing the prepared sets), and
// a merge job that starts when every task has succeeded (afterok). The jobs
// are sbatch scripts in <output>/slurm/ with submit.sh, which chains them;
// each job resumes what an earlier attempt left, so a requeued or resubmitted
// study goes on where it stopped.
#pragma once

#include <filesystem>
#include <string>

namespace hst {

struct SlurmOptions {
  std::filesystem::path campaign_file;
  // The study's folder: prepared/, shard-1/ ... shard-K/, merged/, slurm/.
  // On a cluster it must lie on a file system every node shares.
  std::filesystem::path output;
  std::filesystem::path hstbench;  // the executable the jobs run
  int shards = 1;
  int cpus_per_task = 1;
  std::string partition, time_limit;  // #SBATCH lines when not empty
};

struct SlurmJobs {
  std::filesystem::path folder;  // <output>/slurm
  std::filesystem::path submit;  // submit.sh: sbatch of the three jobs, with dependencies
  std::filesystem::path merged;  // where the merged results will be
};

// Throws ConfigError for shards or CPUs out of range, or a partition or time
// with characters a job script cannot hold.
SlurmJobs write_slurm_jobs(const SlurmOptions& options);

inline constexpr int kMaxShards = 10000;

}  // namespace hst
