// projected_newton allocates nothing in its iteration loop: the allocations
// of a solve (the result, the framework's checks) do not grow with the
// number of iterations. Counted by interposing malloc (glibc), so this file
// is its own test program; sanitizer builds, which own malloc, skip it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "../core/random_instances.hpp"
#include "config/solver_options_file.hpp"

#if !defined(__SANITIZE_ADDRESS__)
namespace {
long allocations = 0;
}
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  ++allocations;
  return __libc_malloc(size);
}
#endif

namespace hst {
namespace {

TEST(ProjectedNewton, AllocatesNothingPerIteration) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "malloc belongs to the sanitizer here";
#else
  std::mt19937 rng(4);
  const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                            Discretisation::kHeun, 5));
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
  }
#endif
}

}  // namespace
}  // namespace hst
