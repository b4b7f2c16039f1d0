// The controller firmware of a processor-in-the-loop run (pil_link.hpp):
// the control kernel (solvers/control_kernel.hpp) with the set-up's solver
// and precision, one whole step per request from the host, timed on
// SysTick around the step and around its solve. After the first step the
// heap is locked (target_runtime.hpp): a step that needed more would end
// the run, and each reply counts its malloc calls.
#include <algorithm>
#include <memory>
#include <type_traits>

#include "embedded/instance_definition.hpp"
#include "embedded/pil_link.hpp"
#include "embedded/semihosting.hpp"
#include "embedded/target_runtime.hpp"
#include "solvers/realtime_solvers.hpp"

namespace hst::embedded {
namespace {

// This firmware's configuration (embedded/CMakeLists.txt): one solver in one precision.
constexpr auto kSolver = static_cast<TargetSolver>(HST_CONTROLLER_SOLVER);
// projected_newton's storage: fixed-size up to its capacity, or allocated
// at the set-up for the longer horizons (then with the Riccati step).
constexpr bool kLong = HST_CONTROLLER_LONG != 0;
constexpr int kFixedHorizon = projected_newton::kFixedCapacity / 2;
using Real = std::conditional_t<HST_CONTROLLER_SINGLE != 0, float, double>;

// Ticks the solve inside a step.
template <typename T>
class TickedSolver final : public StepSolver<T> {
 public:
  explicit TickedSolver(StepSolver<T>& inner) : inner_(inner) {}
  void solve(const BasicOcp<T>& ocp, const Eigen::VectorXd* warm, SolveResult& result) override {
    const std::uint32_t start = ticks_now();
    inner_.solve(ocp, warm, result);
    ticks = ticks_between(start, ticks_now());
  }
  std::uint32_t ticks = 0;

 private:
  StepSolver<T>& inner_;
};

[[noreturn]] void fail(const char* why) {
  print(why);
  exit_with(2);
}

void read_whole(int handle, void* data, std::size_t size) {
  auto* bytes = static_cast<unsigned char*>(data);
  while (size > 0) {  // a FIFO hands over what has arrived
    const std::size_t got = read_file(handle, bytes, size);
    if (got == 0) fail("hst_controller: the host closed the link");
    bytes += got;
    size -= got;
  }
}

PilSetup read_setup() {
  const int in = open_file("pil_setup.bin", "rb");
  if (in < 0) fail("hst_controller: cannot open pil_setup.bin");
  PilSetup setup;
  read_whole(in, &setup, sizeof setup);
  close_file(in);
  if (setup.magic != kPilMagic || setup.version != kPilVersion) {
    fail("hst_controller: pil_setup.bin is not a set-up of this version");
  }
  if (setup.built_for != static_cast<double>(TargetBuild::HST_TARGET_BUILD)) {
    fail("hst_controller: the set-up is for another target");
  }
  if (static_cast<TargetSolver>(setup.solver) != kSolver ||
      (setup.single != 0) != std::is_same_v<Real, float>) {
    fail("hst_controller: the set-up is for another solver or precision than this firmware's");
  }
  if (setup.problem.horizon < 1 || setup.problem.horizon > kMaxHorizon) {
    fail("hst_controller: the horizon is outside 1..kMaxHorizon");
  }
  if (kSolver == TargetSolver::kProjectedNewton &&
      kLong != (setup.problem.horizon > kFixedHorizon)) {
    fail(kLong ? "hst_controller: this firmware is for N > 10 (take the one without _long)"
               : "hst_controller: this firmware holds N <= 10 (take its _long one)");
  }
  return setup;
}

Ukf estimator_of(const PilSetup& s, const OcpDefinition& d) {
  UkfOptions o;
  o.alpha = s.ukf_alpha;
  o.beta = s.ukf_beta;
  o.kappa = s.ukf_kappa;
  o.discretisation = static_cast<Discretisation>(s.ukf_discretisation);
  o.process_std = Eigen::Map<const ExtendedState<double>>(s.process_std);
  o.initial_std = Eigen::Map<const ExtendedState<double>>(s.initial_std);
  o.sigma_dp_Pa = s.sigma_dp_Pa;
  o.sigma_omega_rad_s = s.sigma_omega_rad_s;
  return Ukf(d.parameters, o, d.sampling_time_s,
             Eigen::Map<const ExtendedState<double>>(s.estimate_x0));
}

template <typename T>
std::unique_ptr<StepSolver<T>> solver_of(const PilSetup& s, int horizon, IterationProbe& probe,
                                         double instructions_per_tick) {
  if constexpr (kSolver == TargetSolver::kCoordinateNewton) {
    CoordinateNewtonOptions options;
    options.sweeps = static_cast<int>(s.max_iterations);
    return std::make_unique<RealtimeCoordinateNewton<T>>(horizon, options, &probe);
  } else {
    TickDeadline deadline;
    if (s.deadline_instructions > 0) {
      deadline = {
          .now = ticks_up,
          .start = 0,
          .budget = static_cast<std::uint32_t>(s.deadline_instructions / instructions_per_tick),
          .mask = kTickMask};
    }
    // As the host's solver: fixed-size storage and the dense step up to its
    // capacity, storage allocated here and the Riccati step beyond.
    const int cap = static_cast<int>(s.max_iterations);
    using Solver =
        RealtimeProjectedNewton<T, kLong ? Eigen::Dynamic : projected_newton::kFixedCapacity>;
    return std::make_unique<Solver>(horizon, ProjectedNewtonOptions{}, cap, deadline, &probe);
  }
}

template <typename T>
void fill_reply(PilReply& reply, bool estimate_finite, const ControlKernel<T>& kernel) {
  const SolveResult& solved = kernel.solved();
  reply.estimate_finite = estimate_finite;
  reply.input[0] = kernel.input()[0];
  reply.input[1] = kernel.input()[1];
  reply.status = static_cast<double>(solved.status);
  reply.iterations = solved.iterations;
  reply.cost = solved.cost;
  for (int i = 0; i < 6; ++i) reply.estimate[i] = kernel.estimate()[i];
  for (Eigen::Index i = 0; i < solved.u.size(); ++i) reply.u[i] = solved.u[i];
}

template <typename T>
int run_steps(const PilSetup& setup) {
  const OcpDefinition d = definition_of(setup.problem);
  PilReply reply;
  if (setup.calibration_ticks[0] > 0) {  // a replay: its exec log need not hold the loops
    std::copy(setup.calibration_ticks, setup.calibration_ticks + 2, reply.calibration_ticks);
    std::copy(setup.calibration_instructions, setup.calibration_instructions + 2,
              reply.calibration_instructions);
  } else {
    calibrate(reply.calibration_ticks, reply.calibration_instructions);
  }
  const double instructions_per_tick =
      reply.calibration_instructions[0] / reply.calibration_ticks[0];
  IterationProbe probe{.now = marked_ticks_up, .mask = kTickMask};
  const std::unique_ptr<StepSolver<T>> inner =
      solver_of<T>(setup, d.horizon, probe, instructions_per_tick);
  TickedSolver<T> solver(*inner);
  const WarmStart warm{.enabled = setup.warm_enabled != 0,
                       .shifted = setup.warm_shifted != 0,
                       .shift = static_cast<Shift>(setup.shift)};
  ControlKernel<T> kernel(d, estimator_of(setup, d), warm, solver);
  const int in = open_file("to_target", "rb");
  const int out = open_file("from_target", "wb");
  if (in < 0 || out < 0) fail("hst_controller: cannot open the link's FIFOs");
  for (PilRequest request;;) {
    read_whole(in, &request, sizeof request);
    if (request.step < 0) break;
    const Eigen::Vector2d y(request.y[0], request.y[1]);
    const std::uint32_t mallocs_before = malloc_calls();
    hst_mix_step_begins();
    const std::uint32_t start = ticks_now();
    const bool finite = kernel.step(request.has_measurement != 0 ? &y : nullptr, request.omega_P,
                                    request.reference);
    const std::uint32_t step_ticks = ticks_between(start, ticks_now());
    hst_mix_step_ends();
    reply.step = request.step;
    reply.step_ticks = step_ticks;
    reply.solve_ticks = finite ? solver.ticks : 0;
    reply.iteration_ticks_max = finite ? probe.longest : 0;
    reply.iteration_ticks_total = finite ? probe.total : 0;
    reply.mallocs = malloc_calls() - mallocs_before;
    reply.peak_stack_bytes = peak_stack_bytes();
    reply.heap_bytes = heap_bytes();
    fill_reply(reply, finite, kernel);
    if (!write_file(out, &reply, sizeof reply)) fail("hst_controller: cannot write a reply");
    if (request.step == 0) end_of_setup();
  }
  close_file(out);
  close_file(in);
  return 0;
}

}  // namespace
}  // namespace hst::embedded

extern "C" int harness_main() {
  using namespace hst::embedded;
  start_tick_counter();
  const PilSetup setup = read_setup();
  return run_steps<Real>(setup);
}
