// The instances a target run takes from a results folder's problem sets:
// one horizon a run (the harness's storage is sized for it), at most
// `limit` a set, every set listed with the reason for what it left out;
// and the instance file the harness reads (instance_blob.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "embedded/instance_blob.hpp"
#include "experiments/problem_set.hpp"
#include "results/records.hpp"

namespace hst::embedded {

// The most instances one run takes: their records and answers (2.3 kB an
// instance) within the harness's 4 MB of RAM, with room for its storage.
inline constexpr std::size_t kMaxInstancesPerRun = 1000;

struct LoadedInstances {
  std::vector<ProblemInstance> instances;
  std::vector<record::EmbeddedProblemSet> sets;  // each set: what it gave, what it left out
  int horizon = 0;
};

// From `sets` (named as in `names`): the instances of `horizon` (0: the
// first instance's of N <= kHarnessMaxHorizon). Throws std::runtime_error, with
// each set's reason, when none is left, or more than a run takes.
LoadedInstances select_instances(const std::vector<ProblemSet>& sets,
                                 const std::vector<std::string>& names, int limit, int horizon);

// select_instances on the folder's problem_sets/*.json, in name order.
LoadedInstances load_instances(const std::filesystem::path& results, int limit, int horizon);

// The record of a problem of N <= kHarnessMaxHorizon, its warm start zeros without one.
InstanceRecord instance_record(const OcpDefinition& definition, const Eigen::VectorXd* warm_start);

// instances.bin for the harness, written atomically.
void write_instances(const std::filesystem::path& file,
                     const std::vector<ProblemInstance>& instances);

}  // namespace hst::embedded
