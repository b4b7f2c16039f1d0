// The guard behind every shared solver test body: each registered solver has
// at least one case, so a new back end cannot miss the body.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>

#include "solvers/registry.hpp"

namespace hst::testing_support {

// `cases`: an array of structs with a `solver` name.
template <typename Cases>
void expect_every_registered_solver_in(const Cases& cases) {
  for (const SolverEntry& entry : registered_solvers()) {
    const bool covered = std::any_of(std::begin(cases), std::end(cases),
                                     [&](const auto& c) { return c.solver == entry.name; });
    EXPECT_TRUE(covered) << entry.name << " has no case";
  }
}

}  // namespace hst::testing_support
