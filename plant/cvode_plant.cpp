#include "plant/cvode_plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdlib>
#include <stdexcept>

namespace hst {
namespace {

State<double> to_state(N_Vector v) {
  const sunrealtype* data = N_VGetArrayPointer(v);
  return State<double>(data[0], data[1], data[2], data[3]);
}

}  // namespace

struct CvodePlant::Cvode {
  // What the callbacks read: the plant's model and the held input.
  const PlantModel* model = nullptr;
  const Input<double>* u = nullptr;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector absolute_tolerance = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver solver = nullptr;
  void* memory = nullptr;

  ~Cvode() {
    CVodeFree(&memory);
    SUNLinSolFree(solver);
    SUNMatDestroy(jacobian);
    N_VDestroy(absolute_tolerance);
    N_VDestroy(y);
    SUNContext_Free(&context);
  }
};

namespace {}  // namespace

int CvodePlant::rhs(sunrealtype t, N_Vector y, N_Vector dy, void* data) {
  const Cvode& c = *static_cast<Cvode*>(data);
  const State<double> dx = c.model->rhs(t, to_state(y), *c.u);
  if (!dx.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
  Eigen::Map<State<double>>(N_VGetArrayPointer(dy)) = dx;
  return 0;
}

int CvodePlant::jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector,
                         N_Vector, N_Vector) {
  const Cvode& c = *static_cast<Cvode*>(data);
  const Eigen::Matrix4d A = c.model->jacobian(t, to_state(y));
  if (!A.allFinite()) return 1;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) SM_ELEMENT_D(J, i, j) = A(i, j);
  }
  return 0;
}

namespace {

void keep_message(int, const char* module, const char* function, char* text, void* data) {
  *static_cast<std::string*>(data) = std::string(module) + " " + function + ": " + text;
}

}  // namespace

CvodePlant::CvodePlant(const HstParameters& parameters, const PlantDisturbances& disturbances,
                       const CvodeOptions& options, const State<double>& x0, double t0)
    : model_(parameters, disturbances), x_(x0), t_(t0), cvode_(std::make_unique<Cvode>()) {
  if (!x0.allFinite()) throw std::invalid_argument("plant: initial state must be finite");
  if (!(options.relative_tolerance > 0.0) || !(options.absolute_tolerance.array() > 0.0).all()) {
    throw std::invalid_argument("plant: tolerances must be positive");
  }
  Cvode& s = *cvode_;
  if (SUNContext_Create(nullptr, &s.context) != 0) throw std::runtime_error("SUNContext_Create");
  s.y = N_VNew_Serial(4, s.context);
  s.absolute_tolerance = N_VNew_Serial(4, s.context);
  Eigen::Map<State<double>>(N_VGetArrayPointer(s.y)) = x0;
  Eigen::Map<State<double>>(N_VGetArrayPointer(s.absolute_tolerance)) = options.absolute_tolerance;
  s.memory = CVodeCreate(options.method == CvodeMethod::kBdf ? CV_BDF : CV_ADAMS, s.context);
  s.jacobian = SUNDenseMatrix(4, 4, s.context);
  s.solver = SUNLinSol_Dense(s.y, s.jacobian, s.context);
  s.model = &model_;
  s.u = &u_;
  if (s.memory == nullptr || CVodeInit(s.memory, rhs, t0, s.y) != CV_SUCCESS ||
      CVodeSVtolerances(s.memory, options.relative_tolerance, s.absolute_tolerance) != CV_SUCCESS ||
      CVodeSetLinearSolver(s.memory, s.solver, s.jacobian) != CV_SUCCESS ||
      CVodeSetJacFn(s.memory, jacobian) != CV_SUCCESS ||
      CVodeSetUserData(s.memory, &s) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(s.memory, options.max_steps) != CV_SUCCESS ||
      CVodeSetErrHandlerFn(s.memory, keep_message, &message_) != CV_SUCCESS) {
    throw std::runtime_error("plant: CVODE set-up failed");
  }
}

CvodePlant::~CvodePlant() = default;

PlantStatus CvodePlant::advance(const Input<double>& u, double duration_s) {
  if (status_ != PlantStatus::kOk) return status_;
  Cvode& s = *cvode_;
  u_ = u;
  // The input jumps at the sampling instant: restart the integrator there
  // rather than let it step across the discontinuity.
  Eigen::Map<State<double>>(N_VGetArrayPointer(s.y)) = x_;
  CVodeReInit(s.memory, t_, s.y);
  const double t_end = t_ + duration_s;
  CVodeSetStopTime(s.memory, t_end);
  sunrealtype t_reached = t_;
  const int flag = CVode(s.memory, t_end, s.y, &t_reached, CV_NORMAL);
  x_ = to_state(s.y);
  t_ = t_reached;
  if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) {
    if (!x_.allFinite()) {
      status_ = PlantStatus::kNonFinite;
      message_ = "plant state is not finite";
    }
  } else if (flag == CV_TOO_MUCH_WORK) {
    status_ = PlantStatus::kTooMuchWork;
  } else if (flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE || flag == CV_REPTD_RHSFUNC_ERR ||
             flag == CV_LSETUP_FAIL || flag == CV_LSOLVE_FAIL) {
    status_ = PlantStatus::kConvergenceFailure;
  } else {
    status_ = PlantStatus::kError;
  }
  if (status_ != PlantStatus::kOk && message_.empty()) {
    char* name = CVodeGetReturnFlagName(flag);  // allocated by SUNDIALS
    message_ = std::string("CVODE returned ") + name;
    std::free(name);
  }
  return status_;
}

long CvodePlant::steps_taken() const {
  long steps = 0;
  CVodeGetNumSteps(cvode_->memory, &steps);
  return steps;
}

}  // namespace hst
