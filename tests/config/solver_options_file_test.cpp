// Solvers by name from YAML options: unknown names and unknown or ill-typed
// options are errors that name the YAML path.
#include "config/solver_options_file.hpp"

#include <gtest/gtest.h>

#include "results/schema.hpp"
#include "tests/solvers/config_errors.hpp"
#include "solvers/coordinate_newton.hpp"

namespace hst {
namespace {

using testing_support::solver_error;

TEST(Registry, BuildsCoordinateNewtonWithItsOptions) {
  const auto solver = make_solver(
      "coordinate_newton",
      YAML::Load("{sweeps: 7, perturbation: 1e-5, derivatives: exact, initial_guess: warm_start, "
                 "step_tolerance: 1e-8}"));
  const auto& cn = dynamic_cast<const CoordinateNewton&>(*solver);
  EXPECT_EQ(cn.options().sweeps, 7);
  EXPECT_EQ(cn.options().perturbation, 1e-5);
  EXPECT_EQ(cn.options().derivatives, DerivativeSource::kExact);
  EXPECT_EQ(cn.options().initial_guess, InitialGuess::kWarmStart);
  EXPECT_EQ(cn.options().step_tolerance, 1e-8);
}

// The report finds a run's precision and start by these names (results/schema.hpp).
TEST(Registry, RunFilesNameTheSolverAndItsPrecisionAsTheReportReadsThem) {
  namespace r = schema::resolved;
  for (const char* name : {"coordinate_newton", "projected_newton"}) {
    const auto json = to_json(read_solver_options(name, YAML::Load("{precision: single}")));
    EXPECT_EQ(json.at(r::kSolverName), name);
    EXPECT_EQ(json.at(r::kSolverOptions).at(r::kPrecision), r::kSinglePrecision) << name;
    EXPECT_TRUE(json.at(r::kSolverOptions).contains(r::kInitialGuess)) << name;
  }
}

TEST(Registry, EmptyOptionsGiveThePaperDefaults) {
  const auto solver = make_solver("coordinate_newton", YAML::Node());
  const auto& cn = dynamic_cast<const CoordinateNewton&>(*solver);
  EXPECT_EQ(cn.options().derivatives, DerivativeSource::kCentralDifference);
  EXPECT_EQ(cn.options().initial_guess, InitialGuess::kZeros);
}

TEST(Registry, UnknownSolverSuggestsTheClosestName) {
  const std::string message = solver_error("coordinate_newtn", "{}");
  EXPECT_NE(message.find("solver.name"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'coordinate_newton'"), std::string::npos) << message;
}

TEST(Registry, UnknownOptionIsNamedWithASuggestion) {
  const std::string message = solver_error("coordinate_newton", "{sweps: 3}");
  EXPECT_NE(message.find("solver.options.sweps"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'sweeps'"), std::string::npos) << message;
}

TEST(Registry, IllTypedOrOutOfRangeOptionsAreRejected) {
  EXPECT_NE(solver_error("coordinate_newton", "{sweeps: ten}").find("expected an integer"),
            std::string::npos);
  EXPECT_NE(solver_error("coordinate_newton", "{sweeps: 2.5}").find("expected an integer"),
            std::string::npos);
  EXPECT_NE(solver_error("coordinate_newton", "{sweeps: 0}").find("at least 1"), std::string::npos);
  EXPECT_NE(solver_error("coordinate_newton", "{perturbation: -1}").find("positive"),
            std::string::npos);
  EXPECT_NE(solver_error("coordinate_newton", "{perturbation: .nan}").find("finite"),
            std::string::npos);
  EXPECT_NE(solver_error("coordinate_newton", "{derivatives: adjoint}")
                .find("expected central_difference or exact"),
            std::string::npos);
  EXPECT_NE(solver_error("coordinate_newton", "[1, 2]").find("expected a mapping"),
            std::string::npos);
}

}  // namespace
}  // namespace hst
