#include "embedded/host/pil_run.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "embedded/host/cycle_model.hpp"
#include "embedded/host/exec_log_pipe.hpp"
#include "embedded/host/program_run.hpp"
#include "embedded/host/target_instances.hpp"
#include "embedded/host/target_summary.hpp"
#include "embedded/pil_link.hpp"
#include "solvers/convergence_check.hpp"
#include "solvers/projected_newton/minimiser.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst::embedded {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How far a step's mix may be from its SysTick count: two ticks' rounding
// and the instructions between a mark and the counter's read.
constexpr double kMixToleranceTicks = 2, kMixToleranceInstructions = 16;

PilSetup setup_for(const Scenario& scenario, const Controller& controller,
                   const TargetSpec& target) {
  PilSetup s;
  s.built_for = static_cast<double>(target.build);
  OcpDefinition d = controller.ocp;
  d.reference = Eigen::VectorXd::Zero(d.horizon);
  d.x0 = scenario.estimate_x0.head<4>();
  s.problem = instance_record(d, nullptr);
  std::visit(
      [&](const auto& o) {
        using Options = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<Options, ProjectedNewtonOptions>) {
          s.solver = static_cast<double>(TargetSolver::kProjectedNewton);
          s.max_iterations = std::min(o.max_iterations, controller.budget.max_iterations);
        } else if constexpr (std::is_same_v<Options, CoordinateNewtonOptions>) {
          s.solver = static_cast<double>(TargetSolver::kCoordinateNewton);
          s.max_iterations = std::min(o.sweeps, controller.budget.max_iterations);
        } else {
          throw std::runtime_error("solver " + std::string(controller.solver_name()) +
                                   " has no target build");
        }
      },
      controller.solver);
  s.single = controller.precision() == Precision::kSingle;
  if (std::isfinite(controller.budget.max_wall_time_s))
    s.deadline_instructions = controller.budget.max_wall_time_s * target.clock_hz;
  const WarmStart warm = controller.warm_start_rule();
  s.warm_enabled = warm.enabled && controller.start() != InitialGuess::kZeros;
  s.warm_shifted = warm.shifted;
  s.shift = static_cast<double>(warm.shift);
  const UkfOptions u = estimator_options(scenario, controller);
  s.ukf_alpha = u.alpha;
  s.ukf_beta = u.beta;
  s.ukf_kappa = u.kappa;
  s.ukf_discretisation = static_cast<double>(u.discretisation);
  for (int i = 0; i < 6; ++i) {
    s.process_std[i] = u.process_std[i];
    s.initial_std[i] = u.initial_std[i];
    s.estimate_x0[i] = scenario.estimate_x0[i];
  }
  s.sigma_dp_Pa = u.sigma_dp_Pa;
  s.sigma_omega_rad_s = u.sigma_omega_rad_s;
  return s;
}

void write_bytes(const fs::path& file, const void* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

// QEMU with the firmware, and the two FIFOs to it. Every wait on it is
// bounded by the run's deadline and ends when QEMU does.
class PilLink {
 public:
  PilLink(const TargetSpec& target, const PilOptions& options, const PilSetup& setup,
          const std::vector<std::string>& log_arguments = {})
      : dir_(options.dir), deadline_(Clock::now() + std::chrono::seconds(options.timeout_s)) {
    static std::once_flag ignore_sigpipe;  // a write to a FIFO whose reader died: EPIPE, not death
    std::call_once(ignore_sigpipe, [] { ::signal(SIGPIPE, SIG_IGN); });
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_bytes(dir_ / "pil_setup.bin", &setup, sizeof setup);
    for (const char* fifo : {"to_target", "from_target"}) {
      if (::mkfifo((dir_ / fifo).c_str(), 0600) != 0) {
        throw std::runtime_error("cannot make the FIFO " + (dir_ / fifo).string() + ": " +
                                 std::strerror(errno));
      }
    }
    std::vector<std::string> command = qemu_command(target, options.qemu, options.firmware);
    command.insert(command.end() - 2, log_arguments.begin(), log_arguments.end());
    qemu_ = start_program(command, dir_, dir_ / "qemu.log");
    to_target_ = open_writer();
    from_target_ = ::open((dir_ / "from_target").c_str(), O_RDONLY | O_NONBLOCK);
    if (from_target_ < 0) fail("cannot open from_target");
  }
  ~PilLink() {
    if (to_target_ >= 0) {
      PilRequest end;
      end.step = -1;
      (void)!::write(to_target_, &end, sizeof end);
      ::close(to_target_);
    }
    if (from_target_ >= 0) ::close(from_target_);
    for (int i = 0; i < 200 && !has_ended(qemu_); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    stop_program(qemu_);
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  PilLink(const PilLink&) = delete;
  PilLink& operator=(const PilLink&) = delete;

  PilReply exchange(const PilRequest& request) {
    if (::write(to_target_, &request, sizeof request) != static_cast<ssize_t>(sizeof request)) {
      fail(std::string("cannot write the step's request: ") + std::strerror(errno));
    }
    PilReply reply;
    read_whole(&reply, sizeof reply);
    if (reply.step != request.step) fail("the reply is for another step");
    return reply;
  }

 private:
  [[noreturn]] void fail(const std::string& why) {
    const std::optional<ProgramOutcome> ended = has_ended(qemu_);
    const std::string said = last_lines(dir_ / "qemu.log", 5);
    throw std::runtime_error("processor in the loop: " + why +
                             (ended ? " (QEMU " + ended->outcome + ")" : "") +
                             (said.empty() ? "" : "; QEMU printed:\n" + said));
  }
  void wait_a_little(const char* what) {
    if (has_ended(qemu_)) fail(std::string("QEMU ended before ") + what);
    if (Clock::now() > deadline_) fail(std::string("timed out waiting for ") + what);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // The FIFO's write end opens once the firmware has opened its read end.
  int open_writer() {
    for (;;) {
      const int fd = ::open((dir_ / "to_target").c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) {
        ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
        return fd;
      }
      if (errno != ENXIO) fail(std::string("cannot open to_target: ") + std::strerror(errno));
      wait_a_little("the firmware to open its link");
    }
  }
  void read_whole(void* data, std::size_t size) {
    auto* bytes = static_cast<char*>(data);
    while (size > 0) {
      pollfd p{from_target_, POLLIN, 0};
      if (::poll(&p, 1, 100) > 0 && (p.revents & POLLIN)) {
        const ssize_t got = ::read(from_target_, bytes, size);
        if (got > 0) {
          bytes += got;
          size -= static_cast<std::size_t>(got);
          continue;
        }
      }
      wait_a_little("the firmware's reply");
    }
  }

  fs::path dir_;
  Clock::time_point deadline_;
  RunningProgram qemu_;
  int to_target_ = -1, from_target_ = -1;
};

// The controller on the target, seen from the loop: each step's request
// out, the reply in, and the step's problem rebuilt here in double for the
// records (its J*, eq. 18 and the cost at the answer, measured as the
// host's Solver::solve measures them).
class TargetController final : public LoopController {
 public:
  TargetController(const Scenario& scenario, const Controller& controller, const TargetSpec& target,
                   const PilOptions& options)
      : controller_(controller),
        target_(target),
        setup_(setup_for(scenario, controller, target)),
        link_(target, options, setup_),
        mix_steps_(options.mix_steps) {
    solved_.solver = std::string(controller.solver_name()) + " on " + target.name;
  }

  bool step(int k, const Eigen::Vector2d* y, double omega_P,
            const Eigen::VectorXd& window) override {
    PilRequest request;
    request.step = k;
    request.has_measurement = y != nullptr;
    if (y) std::copy(y->data(), y->data() + 2, request.y);
    request.omega_P = omega_P;
    std::copy(window.data(), window.data() + window.size(), request.reference);
    const PilReply reply = link_.exchange(request);
    if (k < mix_steps_) first_.push_back({request, reply});
    if (k > 0 && reply.mallocs > 0) {
      throw std::runtime_error("processor in the loop: the controller allocated in step " +
                               std::to_string(k));
    }
    if (k == 0) {
      instructions_per_tick_ =
          instructions_per_tick(reply.calibration_ticks, reply.calibration_instructions);
      storage_bytes_ = reply.heap_bytes;  // then the heap is locked
    }
    peak_stack_bytes_ = reply.peak_stack_bytes;
    estimate_ = Eigen::Map<const ExtendedState<double>>(reply.estimate);
    if (reply.estimate_finite == 0) return false;
    record_problem(omega_P, window);
    record_solve(reply);
    input_ = Input<double>(reply.input[0], reply.input[1]);
    counts_.step_instructions = reply.step_ticks * instructions_per_tick_;
    counts_.solve_instructions = reply.solve_ticks * instructions_per_tick_;
    counts_.longest_iteration_instructions = reply.iteration_ticks_max * instructions_per_tick_;
    counts_.fixed_instructions =
        (reply.step_ticks - reply.iteration_ticks_total) * instructions_per_tick_;
    return true;
  }
  const ExtendedState<double>& estimate() const override { return estimate_; }
  const Input<double>& input() const override { return input_; }
  const SolveResult& solved() const override { return solved_; }
  const Ocp& problem() const override { return *problem_; }
  const std::optional<Eigen::VectorXd>& start() const override { return start_; }
  const StepCounts& counts() const override { return counts_; }
  const PilSetup& setup() const { return setup_; }
  // The first steps' requests and replies, for the instruction mix's replay.
  const std::vector<std::pair<PilRequest, PilReply>>& first_steps() const { return first_; }
  double ticks_to_instructions() const { return instructions_per_tick_; }
  double storage_bytes() const { return storage_bytes_; }
  double peak_stack_bytes() const { return peak_stack_bytes_; }

 private:
  // The start the kernel on the target took, as the host's would (the J*
  // search starts from it too).
  std::optional<Eigen::VectorXd> warm_start_given() const {
    const WarmStart rule = controller_.warm_start_rule();
    if (!rule.enabled || controller_.start() == InitialGuess::kZeros || !previous_answer_) {
      return std::nullopt;
    }
    return rule.shifted ? shifted(*previous_answer_, rule.shift) : *previous_answer_;
  }
  // The problem the target solved: the estimate, the input held before it.
  void record_problem(double omega_P, const Eigen::VectorXd& window) {
    OcpDefinition d = controller_.ocp;
    d.x0 = estimate_.head<4>();
    d.previous_input = input_;
    d.exogenous = {omega_P, estimate_[kLeakage], estimate_[kTorqueDisturbance]};
    d.reference = window;
    problem_in(problem_, d);
  }
  void record_solve(const PilReply& reply) {
    const int n = problem_->num_variables();
    const bool usable = Eigen::Map<const Eigen::VectorXd>(reply.u, n).allFinite();
    start_ = warm_start_given();
    if (usable) previous_answer_ = Eigen::Map<const Eigen::VectorXd>(reply.u, n);
    solved_.u = Eigen::Map<const Eigen::VectorXd>(reply.u, n);
    solved_.status = static_cast<SolveStatus>(static_cast<int>(reply.status));
    solved_.iterations = static_cast<int>(reply.iterations);
    solved_.message = std::string(to_string(solved_.status)) + " on " + target_.name;
    solved_.cost = usable ? problem_->cost(solved_.u) : SolveResult::kNaN;
    if (usable && solved_.status == SolveStatus::kConverged) verify_claim();
    solved_.max_bound_violation =
        usable ? problem_->max_bound_violation(solved_.u) : SolveResult::kNaN;
    solved_.solve_time_s = reply.solve_ticks * instructions_per_tick_ / target_.clock_hz;
    solved_.solve_cpu_time_s = solved_.solve_time_s;
  }

  // The target's convergence claim judged as Solver::solve judges the
  // host's: no lower point along the arcs or by Newton in double, at the
  // threshold of the precision it was computed in.
  void verify_claim() {
    const double threshold =
        verified_decrease_threshold(controller_.precision(), kVerifiedDecrease);
    Eigen::VectorXd gradient;
    problem_->cost_gradient(solved_.u, gradient);
    const ClaimCheck check = check_claim(*problem_, solved_.u, gradient, solved_.cost, threshold);
    solved_.verified_decrease = check.relative_decrease;
    if (check.relative_decrease > threshold) {
      solved_.status = SolveStatus::kNotConverged;
      solved_.message = "claimed converged on " + target_.name + ", refuted on the host";
    }
  }

  const Controller& controller_;
  const TargetSpec& target_;
  const PilSetup setup_;
  PilLink link_;
  int mix_steps_ = 0;
  std::vector<std::pair<PilRequest, PilReply>> first_;
  double instructions_per_tick_ = 0.0;
  double storage_bytes_ = 0.0, peak_stack_bytes_ = 0.0;
  ExtendedState<double> estimate_ = ExtendedState<double>::Zero();
  Input<double> input_ = Input<double>(1.0, 0.0);  // the kernel's first held input
  SolveResult solved_;
  std::optional<Ocp> problem_;
  std::optional<Eigen::VectorXd> start_, previous_answer_;
  StepCounts counts_;
};

// The first steps again, on a QEMU that logs what it executes: the same
// requests give the same steps (checked), now with their instruction mix.
InstructionMix replayed_mix(const TargetSpec& target, const PilOptions& options,
                            const TargetController& side) {
  ExecLogPipe pipe(options.dir.string() + "-log");
  {
    PilOptions replay = options;
    replay.dir = options.dir.string() + "-replay";
    PilSetup setup = side.setup();
    const PilReply& first = side.first_steps().front().second;
    std::copy(first.calibration_ticks, first.calibration_ticks + 2, setup.calibration_ticks);
    std::copy(first.calibration_instructions, first.calibration_instructions + 2,
              setup.calibration_instructions);
    PilLink link(target, replay, setup, {"-d", "in_asm,exec,nochain", "-D", pipe.path().string()});
    // Without the loops the counter's phase moves: a step's ticks by one at most.
    for (const auto& [request, reply] : side.first_steps()) {
      const PilReply again = link.exchange(request);
      if (std::abs(again.step_ticks - reply.step_ticks) > 1 ||
          !std::equal(again.u, again.u + std::size(again.u), reply.u) ||
          again.iterations != reply.iterations) {
        throw std::runtime_error("processor in the loop: step " +
                                 std::to_string(static_cast<int>(request.step)) +
                                 " ran otherwise when replayed for its instruction mix");
      }
    }
  }
  return pipe.finish();
}

// The mix's count of each step against the run's, from SysTick: they differ
// by the few instructions between a mark and the counter's read.
void check_mix(const InstructionMix& mix, const TargetController& side) {
  const auto& steps = side.first_steps();
  if (mix.step_instructions.size() != steps.size()) {
    throw std::runtime_error("the instruction mix marks " +
                             std::to_string(mix.step_instructions.size()) + " steps, not " +
                             std::to_string(steps.size()));
  }
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const double timed = steps[k].second.step_ticks * side.ticks_to_instructions();
    const double tolerance =
        kMixToleranceTicks * side.ticks_to_instructions() + kMixToleranceInstructions;
    if (std::abs(mix.step_instructions[k] - timed) > tolerance) {
      throw std::runtime_error("the instruction mix counts " +
                               std::to_string(mix.step_instructions[k]) + " instructions in step " +
                               std::to_string(k) + ", SysTick " + std::to_string(timed));
    }
  }
}

void add_cycles(ClosedLoopResult& result, const TargetController& side, const TargetSpec& target,
                const PilOptions& options) {
  const InstructionMix mix = replayed_mix(target, options, side);
  check_mix(mix, side);
  const CycleModel& model = cycle_model(target.name);
  const Cycles fixed = cycles_of(mix.fixed, model), iterations = cycles_of(mix.iterations, model);
  const double n_fixed = mix.fixed.instructions(), n_iterations = mix.iterations.instructions();
  result.target_cpi = {fixed.nominal / n_fixed, iterations.nominal / n_iterations};
  result.target_cpi_pessimistic = {fixed.pessimistic / n_fixed,
                                   iterations.pessimistic / n_iterations};
  result.target_mix_steps = static_cast<int>(mix.step_instructions.size());
}

}  // namespace

fs::path controller_firmware(const TargetSpec& target, const fs::path& build_root,
                             const Controller& controller) {
  const bool single = controller.precision() == Precision::kSingle;
  const bool long_horizon = std::holds_alternative<ProjectedNewtonOptions>(controller.solver) &&
                            2 * controller.ocp.horizon > projected_newton::kFixedCapacity;
  return build_root / target.name / "embedded" /
         ("hst_controller_" + std::string(controller.solver_name()) +
          (single ? "_single" : "_double") + (long_horizon ? "_long" : "") + ".elf");
}

ClosedLoopResult run_closed_loop_on_target(const Scenario& scenario, const Controller& controller,
                                           unsigned seed, const TargetSpec& target,
                                           const PilOptions& options,
                                           const ClosedLoopHooks& hooks) {
  if (!fs::is_regular_file(options.firmware)) {
    throw std::runtime_error("the controller firmware " + options.firmware.string() +
                             " is missing: build it with `cmake --preset " + target.name +
                             " && cmake --build --preset " + target.name + "`");
  }
  TargetController side(scenario, controller, target, options);
  ClosedLoopResult result = run_closed_loop(scenario, controller, seed, side, hooks);
  result.target_clock_hz = target.clock_hz;
  const std::array<double, 3> sizes = elf_sections(options.size_tool, options.firmware);
  result.target_footprint = {.flash_bytes = sizes[0] + sizes[1],
                             .static_ram_bytes = sizes[1] + sizes[2],
                             .storage_bytes = side.storage_bytes(),
                             .peak_stack_bytes = side.peak_stack_bytes()};
  // The most spans a solve can have (IterationProbe): every sweep; every
  // call of projected_newton's iteration body, the one that stops too.
  const PilSetup& setup = side.setup();
  result.target_iteration_cap =
      static_cast<int>(setup.max_iterations) +
      (static_cast<TargetSolver>(setup.solver) == TargetSolver::kProjectedNewton ? 1 : 0);
  if (!side.first_steps().empty()) add_cycles(result, side, target, options);
  return result;
}

}  // namespace hst::embedded
