// The target harness: reads a problem set's instances from the host
// (instances.bin, instance_blob.hpp), solves each one warm and cold with
// coordinate_newton (10 sweeps) and projected_newton in double and in
// single precision, and once more with a deadline on SysTick that must stop
// the solve, counts SysTick ticks and malloc calls around each solve
// and writes the answers to answers.bin. The host converts ticks to
// instructions by the calibration loops and checks every answer
// (embedded/host/target_run.cpp).
#include <memory>
#include <optional>
#include <vector>

#include "embedded/instance_definition.hpp"
#include "embedded/semihosting.hpp"
#include "embedded/target_runtime.hpp"
#include "solvers/coordinate_newton.hpp"
#include "solvers/projected_newton/minimiser.hpp"

namespace hst::embedded {
namespace {

// The request Solver::solve would make: the warm guess projected, or zeros
// as each solver takes them (literal for coordinate_newton).
SolveRequest request_for(const Ocp& ocp, const InstanceRecord& r, bool warm, TargetSolver solver,
                         int max_iterations) {
  SolveRequest request;
  const Eigen::VectorXd guess =
      Eigen::Map<const Eigen::VectorXd>(r.initial_guess, ocp.num_variables());
  const ZeroStart zeros =
      solver == TargetSolver::kCoordinateNewton ? ZeroStart::kLiteral : ZeroStart::kProjected;
  request.initial = start_point(ocp, warm ? &guess : nullptr, zeros);
  request.start = warm ? InitialGuess::kWarmStart : InitialGuess::kZeros;
  request.max_iterations = max_iterations;
  return request;
}

template <typename T>
using Minimiser = projected_newton::Minimiser<T, projected_newton::kFixedCapacity>;

// A projected_newton solve in a function of its own, never inlined into the
// harness: the check for double arithmetic in float
// (scripts/soft_float_calls.sh) starts from the float one's symbol, as it
// does from run_sweeps<float>.
template <typename T>
[[gnu::noinline]] void solve_projected_newton(Minimiser<T>& minimiser, const BasicOcp<T>& ocp,
                                              const SolveRequest& request, SolveResult& result) {
  minimiser.run(ocp, request, result);
}

// What one instance needs, built before its solves are counted.
struct Problem {
  Ocp in_double;
  BasicOcp<float> in_single;
};

// The instance's problem: updated in place where it is the previous one's
// problem at another step (as a controller's is, without allocating), else
// built again from the blocks the previous one frees, as the first was.
void load(std::optional<Problem>& problem, const OcpDefinition& d) {
  if (problem && problem->in_double.has_structure_of(d)) {
    problem->in_double.update_step(d);
    problem->in_single.update_step(d);
    return;
  }
  problem.reset();
  problem.emplace(Problem{Ocp(d), BasicOcp<float>(d)});
}

class Harness {
 public:
  explicit Harness(int horizon)
      : cn_double_(sweep_for<double>(horizon, cn_options_)),
        cn_single_(sweep_for<float>(horizon, cn_options_)),
        pn_double_(horizon, false, pn_options_),
        pn_single_(horizon, false, pn_options_) {}

  AnswerRecord solve(const Problem& problem, const InstanceRecord& record, int index,
                     TargetSolver solver, bool single, bool warm, double deadline_ticks = 0) {
    const int max_iterations =
        solver == TargetSolver::kCoordinateNewton ? cn_options_.sweeps : pn_options_.max_iterations;
    SolveRequest request = request_for(problem.in_double, record, warm, solver, max_iterations);
    SolveResult result;
    result.u.resize(problem.in_double.num_variables());  // the answer's storage, before the count
    result.message.reserve(160);
    const std::uint32_t mallocs_before = malloc_calls();
    if (deadline_ticks > 0) {
      request.ticks = {.now = ticks_up,
                       .start = ticks_up(),
                       .budget = static_cast<std::uint32_t>(deadline_ticks),
                       .mask = kTickMask};
    }
    const std::uint32_t start = ticks_now();
    if (solver == TargetSolver::kCoordinateNewton) {
      if (single) {
        run_sweeps(cn_single_, problem.in_single, cn_options_, request, result);
      } else {
        run_sweeps(cn_double_, problem.in_double, cn_options_, request, result);
      }
    } else if (single) {
      solve_projected_newton(pn_single_, problem.in_single, request, result);
    } else {
      solve_projected_newton(pn_double_, problem.in_double, request, result);
    }
    const std::uint32_t ticks = ticks_between(start, ticks_now());
    AnswerRecord a{};
    a.instance = index;
    a.solver = static_cast<double>(solver);
    a.single = single;
    a.warm = warm;
    a.status = static_cast<double>(result.status);
    a.iterations = result.iterations;
    a.ticks = ticks;
    a.mallocs = malloc_calls() - mallocs_before;
    a.deadline_ticks = deadline_ticks;
    for (Eigen::Index i = 0; i < result.u.size(); ++i) a.u[i] = result.u[i];
    return a;
  }

 private:
  ProjectedNewtonOptions pn_options_;
  CoordinateNewtonOptions cn_options_;
  CoordinateSweep<double> cn_double_;
  CoordinateSweep<float> cn_single_;
  Minimiser<double> pn_double_;
  Minimiser<float> pn_single_;
};

std::vector<InstanceRecord> read_instances() {
  const int in = open_file("instances.bin", "rb");
  if (in < 0) {
    print("hst_target: cannot open instances.bin");
    exit_with(2);
  }
  InstancesHeader header;
  if (read_file(in, &header, sizeof header) != sizeof header || header.magic != kInstancesMagic ||
      header.version != kVersion) {
    print("hst_target: instances.bin is not an instance file of this version");
    exit_with(2);
  }
  std::vector<InstanceRecord> records(static_cast<std::size_t>(header.count));
  const std::size_t bytes = records.size() * sizeof(InstanceRecord);
  if (read_file(in, records.data(), bytes) != bytes) {
    print("hst_target: instances.bin is truncated");
    exit_with(2);
  }
  close_file(in);
  return records;
}

}  // namespace
}  // namespace hst::embedded

extern "C" int harness_main() {
  using namespace hst::embedded;
  start_tick_counter();
  AnswersHeader header;
  header.built_for = static_cast<double>(TargetBuild::HST_TARGET_BUILD);
  calibrate(header.calibration_ticks, header.calibration_instructions);
  const std::vector<InstanceRecord> records = read_instances();
  std::vector<AnswerRecord> answers;
  answers.reserve(records.size() * kAnswersPerInstance);
  const int horizon = records.empty() ? 1 : static_cast<int>(records.front().horizon);
  if (horizon < 1 || horizon > kHarnessMaxHorizon) exit_with(2);  // beyond its fixed storage
  const std::uint32_t before_solvers = heap_bytes();
  Harness harness(horizon);
  header.solver_heap_bytes = heap_bytes() - before_solvers;
  // The set-up is the solvers' storage and the first instance, its problem
  // and its solves (the requests and results around them allocate, outside
  // the counted solves): from then on _sbrk fails (and counts the attempt),
  // so that anything needing more heap would end the run. The solves
  // themselves must not call malloc (counted per solve).
  std::optional<Problem> problem;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (static_cast<int>(records[i].horizon) != horizon) exit_with(2);  // one horizon a file
    load(problem, definition_of(records[i]));
    for (TargetSolver solver : {TargetSolver::kCoordinateNewton, TargetSolver::kProjectedNewton}) {
      for (bool single : {false, true}) {
        for (bool warm : {true, false}) {
          answers.push_back(
              harness.solve(*problem, records[i], static_cast<int>(i), solver, single, warm));
        }
      }
    }
    answers.push_back(harness.solve(*problem, records[i], static_cast<int>(i),
                                    TargetSolver::kProjectedNewton, true, false, kDeadlineTicks));
    if (i == 0) end_of_setup();
  }
  header.count = static_cast<double>(answers.size());
  header.peak_stack_bytes = peak_stack_bytes();
  header.sbrk_after_setup = sbrk_calls_after_setup();
  header.heap_bytes_at_end = heap_bytes();
  const int out = open_file("answers.bin", "wb");
  if (out < 0 || !write_file(out, &header, sizeof header) ||
      !write_file(out, answers.data(), answers.size() * sizeof(AnswerRecord))) {
    print("hst_target: cannot write answers.bin");
    return 2;
  }
  close_file(out);
  return 0;
}
