// projected_newton allocates nothing in its iteration loop: the allocations
// of a solve (the result, the framework's checks) do not grow with the
// number of iterations. Counted by interposing malloc, calloc, realloc and
// the aligned allocations (glibc; operator new calls them), so this file is
// its own test program; sanitizer builds, which own malloc, skip it.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>
#include <random>
#include <vector>

#include "../core/random_instances.hpp"
#include "config/solver_options_file.hpp"
#include "solvers/realtime_solvers.hpp"

#if !defined(__SANITIZE_ADDRESS__)
namespace {
long allocations = 0;
}
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  ++allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  ++allocations;
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++allocations;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++allocations;
  *out = __libc_memalign(alignment, size);
  return *out || size == 0 ? 0 : ENOMEM;
}
}
#endif

namespace hst {
namespace {

TEST(ProjectedNewton, AllocatesNothingPerIteration) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "malloc belongs to the sanitizer here";
#else
  std::mt19937 rng(4);
  OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                Discretisation::kHeun, 5);
  const Ocp plain(d);
  d.cost.weights.w_du_M = d.cost.weights.w_du_P = d.cost.weights.w1;  // 6-state Riccati stages
  const Ocp with_rate(d);
  int checked = 0;
  for (const Ocp* ocp_of_case : {&plain, &with_rate}) {
    const Ocp& ocp = *ocp_of_case;
    for (const char* options : {"{hessian: exact}", "{hessian: gauss_newton}", "{step: riccati}",
                                "{step: riccati, hessian: exact}"}) {
      const auto solver = make_solver("projected_newton", YAML::Load(options));
      // The first solve of a horizon sets up the storage; stopped one short of
      // convergence, no solve reaches the framework's (allocating) check.
      const int short_of_convergence = solver->solve(ocp).iterations - 1;
      ASSERT_GE(short_of_convergence, 2) << options;
      const auto count = [&](int max_iterations) {
        const long before = allocations;
        const SolveResult result =
            solver->solve(ocp, std::nullopt, {.max_iterations = max_iterations});
        EXPECT_EQ(result.iterations, max_iterations) << options;
        return allocations - before;
      };
      const long one = count(1);
      const long more = count(short_of_convergence);
      EXPECT_GT(one, 0);  // the interposition works: the result vector at least
      EXPECT_LE(more, one) << options;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8);
#endif
}

// The next NMPC step's problem in place (BasicOcp<T>::update_step, what a
// controller does each step) allocates nothing, in double and in float.
TEST(OcpUpdate, AllocatesNothing) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "malloc belongs to the sanitizer here";
#else
  std::mt19937 rng(8);
  OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kTorque,
                                                                Discretisation::kHeun, 5);
  Ocp in_double(d);
  BasicOcp<float> in_single(d);
  d.x0 *= 1.1;
  d.reference *= 0.9;
  d.exogenous.tau_U += 1.0;
  const long before = allocations;
  in_double.update_step(d);
  in_single.update_step(d);
  EXPECT_EQ(allocations - before, 0);
  EXPECT_EQ(in_single.x0(), d.x0.cast<float>());
#endif
}

// A whole control step (the UKF's correction, the problem's update, the
// real-time solve, the shift) allocates nothing once the kernel is made,
// for each real-time solver in double and in float.
#if !defined(__SANITIZE_ADDRESS__)
template <typename T, typename RealtimeSolver>
long allocations_in_steps(RealtimeSolver& solver, int horizon = 5) {
  std::mt19937 rng(9);
  const OcpDefinition d = testing_support::operating_point_definition(
      rng, Objective::kTorque, Discretisation::kHeun, horizon);
  ExtendedState<double> x0;
  x0 << d.x0, d.exogenous.q_U, d.exogenous.tau_U;
  ControlKernel<T> kernel(d, Ukf(d.parameters, UkfOptions{}, d.sampling_time_s, x0), WarmStart{},
                          solver);
  const std::vector<double> window(d.reference.data(), d.reference.data() + horizon);
  Eigen::Vector2d y(d.x0[kPressure], d.x0[kOmegaM]);
  EXPECT_TRUE(kernel.step(nullptr, d.exogenous.omega_P, window.data()));
  const long before = allocations;
  for (int k = 0; k < 5; ++k) {
    y *= 1.01;
    EXPECT_TRUE(kernel.step(&y, d.exogenous.omega_P, window.data()));
    EXPECT_GT(kernel.solved().iterations, 0);
  }
  return allocations - before;
}
#endif

TEST(ControlKernel, AWholeStepAllocatesNothing) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "malloc belongs to the sanitizer here";
#else
  RealtimeProjectedNewton<double> pn_double(5, ProjectedNewtonOptions{}, 500);
  RealtimeProjectedNewton<float> pn_single(5, ProjectedNewtonOptions{}, 500);
  RealtimeProjectedNewton<double, Eigen::Dynamic> riccati(5, {.step = NewtonStep::kRiccati}, 500);
  RealtimeCoordinateNewton<double> cn_double(5, CoordinateNewtonOptions{});
  RealtimeCoordinateNewton<float> cn_single(5, CoordinateNewtonOptions{});
  EXPECT_EQ(allocations_in_steps<double>(pn_double), 0);
  EXPECT_EQ(allocations_in_steps<float>(pn_single), 0);
  EXPECT_EQ(allocations_in_steps<double>(riccati), 0);
  // N = 20, beyond the fixed storage, as a target's firmware runs it.
  RealtimeProjectedNewton<double, Eigen::Dynamic> long_double(20, ProjectedNewtonOptions{}, 500);
  RealtimeProjectedNewton<float, Eigen::Dynamic> long_single(20, ProjectedNewtonOptions{}, 500);
  EXPECT_EQ(allocations_in_steps<double>(long_double, 20), 0);
  EXPECT_EQ(allocations_in_steps<float>(long_single, 20), 0);
  EXPECT_EQ(allocations_in_steps<double>(cn_double), 0);
  EXPECT_EQ(allocations_in_steps<float>(cn_single), 0);
#endif
}

// Each interposed function counts (calloc and realloc do not go through
// malloc in glibc).
TEST(Interposition, CountsEveryAllocationFunction) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "malloc belongs to the sanitizer here";
#else
  const long before = allocations;
  static void* volatile kept[3];  // escapes: the compiler may not elide the calls
  kept[0] = std::calloc(4, 8);
  kept[0] = std::realloc(kept[0], 4096);
  kept[1] = std::aligned_alloc(64, 128);
  void* c = nullptr;
  ASSERT_EQ(posix_memalign(&c, 64, 128), 0);
  kept[2] = c;
  for (void* p : kept) std::free(p);
  EXPECT_EQ(allocations - before, 4);
#endif
}

}  // namespace
}  // namespace hst
