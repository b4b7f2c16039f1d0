// The high-fidelity plant: PlantModel integrated by SUNDIALS CVODE (BDF with
// Newton iteration, a dense linear solver and the analytic Jacobian; Adams as
// an option) over each sampling interval with the input held. Tolerances are
// tight by default. An integrator failure is a recorded status with CVODE's
// message, and the state reached so far stays available.
#pragma once

#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <memory>
#include <string>
#include <string_view>

#include "core/enum_names.hpp"
#include "plant/plant_model.hpp"

namespace hst {

enum class CvodeMethod { kBdf, kAdams };
inline constexpr EnumNames<CvodeMethod, 2> kCvodeMethodNames{
    {{CvodeMethod::kBdf, "bdf"}, {CvodeMethod::kAdams, "adams"}}};

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kBdf;
  double relative_tolerance = 1e-10;
  // Per state, in its unit: alpha_M, alpha_P (normalised), dp (Pa), omega_M (rad/s).
  State<double> absolute_tolerance = State<double>(1e-12, 1e-12, 1e-4, 1e-10);
  long max_steps = 100000;  // per sampling interval
};

enum class PlantStatus { kOk, kTooMuchWork, kConvergenceFailure, kNonFinite, kError };
inline constexpr EnumNames<PlantStatus, 5> kPlantStatusNames{
    {{PlantStatus::kOk, "ok"},
     {PlantStatus::kTooMuchWork, "too_much_work"},
     {PlantStatus::kConvergenceFailure, "convergence_failure"},
     {PlantStatus::kNonFinite, "non_finite"},
     {PlantStatus::kError, "integrator_error"}}};
inline std::string_view to_string(PlantStatus s) { return enum_name(kPlantStatusNames, s); }

class CvodePlant {
 public:
  // Throws std::invalid_argument for a non-finite x0 or tolerances that are
  // not positive.
  CvodePlant(const HstParameters& parameters, const PlantDisturbances& disturbances,
             const CvodeOptions& options, const State<double>& x0, double t0 = 0.0);
  ~CvodePlant();
  CvodePlant(const CvodePlant&) = delete;
  CvodePlant& operator=(const CvodePlant&) = delete;

  // Integrates over [t, t + duration_s] with u held. After a failure the
  // state is where CVODE stopped, and later calls return the same status.
  PlantStatus advance(const Input<double>& u, double duration_s);

  const State<double>& state() const { return x_; }
  double time() const { return t_; }
  const PlantModel& model() const { return model_; }
  PlantStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  // CVODE's steps in the last sampling interval.
  long steps_taken() const;

 private:
  struct Cvode;  // SUNDIALS objects, and what the callbacks read
  static int rhs(sunrealtype t, N_Vector y, N_Vector dy, void* data);
  static int jacobian(sunrealtype t, N_Vector y, N_Vector f, SUNMatrix J, void* data, N_Vector t1,
                      N_Vector t2, N_Vector t3);
  PlantModel model_;
  State<double> x_;
  double t_;
  Input<double> u_ = Input<double>::Zero();
  PlantStatus status_ = PlantStatus::kOk;
  std::string message_;
  std::unique_ptr<Cvode> cvode_;
};

}  // namespace hst
