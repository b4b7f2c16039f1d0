// The "real system" of the closed-loop studies: eq. 9 with the true
// disturbances of eq. 28 and the scenario signals of V.A, on the plant's own
// parameter set. The leakage is q_U = c dp; the disturbance torque
// tau_U = kappa J_V d(omega)/dt + F tanh(omega / s) + tau_L(t) contains the
// acceleration itself, so eq. 8 is solved for it:
//   (1 + kappa) J_V d(omega)/dt = tau_M - d_V omega - F tanh(omega / s) - tau_L.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "core/model_derivatives.hpp"

namespace hst {

// offset + amplitude sin(2 pi f t): constant when the amplitude is zero.
struct Harmonic {
  double offset = 0.0;
  double amplitude = 0.0;
  double frequency_hz = 0.0;
  double at(double t) const {
    return offset + amplitude * std::sin(2.0 * std::numbers::pi * frequency_hz * t);
  }
};

struct PlantDisturbances {
  double leakage_per_pascal = 1e-12;  // c of q_U = c dp, m^3/(s Pa), eq. 28
  double inertial_fraction = 0.1;     // kappa of eq. 28
  double friction_torque_Nm = 7.0;    // F of eq. 28
  double friction_speed_rad_s = 0.1;  // s of eq. 28
  Harmonic pump_speed_rad_s{700.0 * std::numbers::pi / 30.0, 0.0, 0.0};
  Harmonic load_torque_Nm{};  // tau_L, added to tau_U
};

class PlantModel {
 public:
  PlantModel(const HstParameters& parameters, const PlantDisturbances& disturbances)
      : coefficients_(parameters), disturbances_(disturbances), J_V_(parameters.J_V) {}

  const PlantDisturbances& disturbances() const { return disturbances_; }
  const ModelCoefficients& coefficients() const { return coefficients_; }

  // The static part of tau_U at speed omega (everything but the inertial term).
  double static_torque(double omega, double t) const {
    const PlantDisturbances& d = disturbances_;
    return d.friction_torque_Nm * std::tanh(omega / d.friction_speed_rad_s) +
           d.load_torque_Nm.at(t);
  }

  State<double> rhs(double t, const State<double>& x, const Input<double>& u) const {
    const double q_U = disturbances_.leakage_per_pascal * x[kPressure];
    State<double> dx = dynamics(coefficients_, x, u, disturbances_.pump_speed_rad_s.at(t), q_U,
                                static_torque(x[kOmegaM], t));
    dx[kOmegaM] /= 1.0 + disturbances_.inertial_fraction;
    return dx;
  }

  // d rhs / dx, exact (CVODE's Newton iteration uses it).
  Eigen::Matrix4d jacobian(double t, const State<double>& x) const {
    const ModelCoefficients& c = coefficients_;
    const PlantDisturbances& d = disturbances_;
    const Displacements<double> at_x = displacements(c, x);
    const ModelDerivatives m = model_derivatives(c, x, at_x, d.pump_speed_rad_s.at(t),
                                                 d.leakage_per_pascal * x[kPressure]);
    const double sech = 1.0 / std::cosh(x[kOmegaM] / d.friction_speed_rad_s);
    const double friction_slope = d.friction_torque_Nm * sech * sech / d.friction_speed_rad_s;
    const double inertia = (1.0 + d.inertial_fraction) * J_V_;
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A(kAlphaM, kAlphaM) = -c.inv_T_uM;
    A(kAlphaP, kAlphaP) = -c.inv_T_uP;
    A(kPressure, kAlphaM) = m.rate_d_alpha_M;
    A(kPressure, kAlphaP) = m.rate_d_alpha_P;
    A(kPressure, kPressure) = -c.inv_C_H * d.leakage_per_pascal;
    A(kPressure, kOmegaM) = m.rate_d_omega;
    A(kOmegaM, kAlphaM) = m.torque.d_alpha_M / inertia;
    A(kOmegaM, kPressure) = m.torque.d_dp / inertia;
    A(kOmegaM, kOmegaM) = -(c.damping * J_V_ + friction_slope) / inertia;
    return A;
  }

 private:
  ModelCoefficients coefficients_;
  PlantDisturbances disturbances_;
  double J_V_;
};

}  // namespace hst
