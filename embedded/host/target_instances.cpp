#include "embedded/host/target_instances.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>

#include "config/problem_set_file.hpp"
#include "core/text.hpp"
#include "embedded/instance_blob.hpp"
#include "results/results_store.hpp"
#include "results/schema.hpp"

namespace hst::embedded {
namespace fs = std::filesystem;

InstanceRecord instance_record(const OcpDefinition& d, const Eigen::VectorXd* warm_start) {
  InstanceRecord r{};
  int i = 0;
  HstParameters p = d.parameters;
  for_each_parameter(p, [&](const char*, double& value) { r.parameters[i++] = value; });
  r.objective = static_cast<double>(d.cost.objective);
  r.pressure_term = static_cast<double>(d.cost.pressure_term);
  r.pressure_unit = static_cast<double>(d.cost.pressure_unit);
  r.discretisation = static_cast<double>(d.discretisation);
  const CostWeights& w = d.cost.weights;
  const double weights[7] = {w.w1, w.w2, w.w3, w.w4, w.p, w.w_du_M, w.w_du_P};
  std::copy(weights, weights + 7, r.weights);
  r.horizon = d.horizon;
  r.sampling_time_s = d.sampling_time_s;
  r.omega_P = d.exogenous.omega_P;
  r.q_U = d.exogenous.q_U;
  r.tau_U = d.exogenous.tau_U;
  for (int k = 0; k < 4; ++k) r.x0[k] = d.x0[k];
  r.previous_input[0] = d.previous_input[0];
  r.previous_input[1] = d.previous_input[1];
  for (int k = 0; k < d.horizon; ++k) r.reference[k] = d.reference[k];
  for (int k = 0; k < 2 * d.horizon; ++k) r.initial_guess[k] = warm_start ? (*warm_start)[k] : 0.0;
  return r;
}

namespace {

InstanceRecord to_record(const ProblemInstance& instance) {
  return instance_record(instance.definition,
                         instance.warm_start ? &*instance.warm_start : nullptr);
}

std::vector<fs::path> problem_set_files(const fs::path& results) {
  const std::vector<fs::path> files = files_in(results / schema::file::kProblemSets, ".json");
  if (files.empty()) {
    throw std::runtime_error(results.string() + " has no problem sets (problem_sets/*.json)");
  }
  return files;
}

// The horizon the run takes: `wanted`, or the first instance's within the
// harness's capacity.
int horizon_to_run(const std::vector<ProblemSet>& sets, int wanted) {
  if (wanted > 0) return wanted;
  for (const ProblemSet& set : sets) {
    for (const ProblemInstance& instance : set.instances) {
      if (instance.definition.horizon <= kHarnessMaxHorizon) return instance.definition.horizon;
    }
  }
  return 0;
}

record::EmbeddedProblemSet take_from(const ProblemSet& set, const std::string& name, int horizon,
                                     int limit, std::vector<ProblemInstance>& out) {
  record::EmbeddedProblemSet taken{name, 0, ""};
  std::map<int, int> other_horizons;  // N: instances
  for (const ProblemInstance& instance : set.instances) {
    const int N = instance.definition.horizon;
    if (N != horizon) {
      ++other_horizons[N];
    } else if (limit == 0 || taken.instances < limit) {
      out.push_back(instance);
      ++taken.instances;
    }
  }
  std::vector<std::string> reasons;
  if (set.instances.empty()) reasons.push_back("it has no instances");
  for (const auto& [N, count] : other_horizons) {
    reasons.push_back(std::to_string(count) + " of N = " + std::to_string(N) +
                      (N > kHarnessMaxHorizon
                           ? ", beyond the harness's N <= " + std::to_string(kHarnessMaxHorizon)
                           : ", not this run's N = " + std::to_string(horizon) + " (--horizon " +
                                 std::to_string(N) + " runs them)"));
  }
  const int over_limit = static_cast<int>(set.instances.size()) - taken.instances -
                         std::accumulate(other_horizons.begin(), other_horizons.end(), 0,
                                         [](int sum, const auto& e) { return sum + e.second; });
  if (over_limit > 0) reasons.push_back(std::to_string(over_limit) + " over --limit");
  taken.left_out = join(reasons, "; ");
  return taken;
}

}  // namespace

LoadedInstances select_instances(const std::vector<ProblemSet>& sets,
                                 const std::vector<std::string>& names, int limit, int horizon) {
  LoadedInstances loaded;
  loaded.horizon = horizon_to_run(sets, horizon);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    loaded.sets.push_back(take_from(sets[i], names[i], loaded.horizon, limit, loaded.instances));
  }
  if (loaded.instances.empty()) {
    std::vector<std::string> reasons;
    for (const auto& set : loaded.sets) reasons.push_back(set.name + ": " + set.left_out);
    throw std::runtime_error("no instance to run on the target: " + join(reasons, "; "));
  }
  if (loaded.instances.size() > kMaxInstancesPerRun) {
    throw std::runtime_error(std::to_string(loaded.instances.size()) +
                             " instances of N = " + std::to_string(loaded.horizon) +
                             " do not fit the harness's RAM, which holds at most " +
                             std::to_string(kMaxInstancesPerRun) +
                             " and their answers: use --limit");
  }
  return loaded;
}

LoadedInstances load_instances(const fs::path& results, int limit, int horizon) {
  std::vector<ProblemSet> sets;
  std::vector<std::string> names;
  for (const fs::path& file : problem_set_files(results)) {
    sets.push_back(load_problem_set_file(file.string()));
    names.push_back(file.stem().string() + " (" + sets.back().name + ")");
  }
  return select_instances(sets, names, limit, horizon);
}

void write_instances(const fs::path& file, const std::vector<ProblemInstance>& instances) {
  std::string bytes;
  InstancesHeader header;
  header.count = static_cast<double>(instances.size());
  bytes.append(reinterpret_cast<const char*>(&header), sizeof header);
  for (const ProblemInstance& instance : instances) {
    const InstanceRecord record = to_record(instance);
    bytes.append(reinterpret_cast<const char*>(&record), sizeof record);
  }
  write_file_atomically(file, bytes);
}

}  // namespace hst::embedded
