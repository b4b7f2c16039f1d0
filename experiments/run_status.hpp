// How a run ended: a closed-loop run, a problem set or an open-loop run.
// The names are what run files record (docs/results.md).
#pragma once

#include <string_view>

#include "core/enum_names.hpp"
#include "plant/cvode_plant.hpp"

namespace hst {

enum class RunStatus {
  kOk,                // finished as asked
  kCancelled,         // stopped by a request (Ctrl-C): nothing is recorded
  kSolverFailure,     // some steps returned no finite solution: the input was held
  kEstimatorFailure,  // the UKF estimate stopped being finite
  kLostReference,     // finished, but met the scenario's tracking-loss criterion
  kTooMuchWork,       // the plant's integrator: see PlantStatus
  kConvergenceFailure,
  kNonFinite,
  kIntegratorError,
  kFailed,  // an exception: `message` says which
};

inline constexpr EnumNames<RunStatus, 10> kRunStatusNames{{
    {RunStatus::kOk, "ok"},
    {RunStatus::kCancelled, "cancelled"},
    {RunStatus::kSolverFailure, "solver_failure"},
    {RunStatus::kEstimatorFailure, "estimator_failure"},
    {RunStatus::kLostReference, "lost_reference"},
    {RunStatus::kTooMuchWork, "too_much_work"},
    {RunStatus::kConvergenceFailure, "convergence_failure"},
    {RunStatus::kNonFinite, "non_finite"},
    {RunStatus::kIntegratorError, "integrator_error"},
    {RunStatus::kFailed, "failed"},
}};

inline std::string_view to_string(RunStatus s) { return enum_name(kRunStatusNames, s); }

// The run's status when the plant stopped with `status`.
inline RunStatus run_status(PlantStatus status) {
  switch (status) {
    case PlantStatus::kOk:
      return RunStatus::kOk;
    case PlantStatus::kTooMuchWork:
      return RunStatus::kTooMuchWork;
    case PlantStatus::kConvergenceFailure:
      return RunStatus::kConvergenceFailure;
    case PlantStatus::kNonFinite:
      return RunStatus::kNonFinite;
    case PlantStatus::kError:
      return RunStatus::kIntegratorError;
  }
  return RunStatus::kIntegratorError;
}

}  // namespace hst
