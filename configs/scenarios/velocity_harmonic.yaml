# Velocity tracking (eq. 10) with a harmonic pump speed and load torque (paper
# V.A, Figs. 12-14). The reference ramps from 30 to 130 rad/s and back, so the
# pump saturates in range 1 and the motor angle then drops (range 2, Fig. 10).
name: velocity_harmonic
description: velocity tracking, harmonic pump speed (700 +- 50 rpm) and load (5 +- 5 N m, 0.1 Hz)
objective: velocity
duration_s: 60
settling_time_s: 2
reference:
  initial: 30
  segments:
    - {duration_s: 5, to: 30}
    - {duration_s: 20, to: 130}
    - {duration_s: 10, to: 130}
    - {duration_s: 20, to: 30}
pump_speed_rad_s: {offset: 73.3, amplitude: 5.2, frequency_hz: 0.1}
load_torque_Nm: {offset: 5.0, amplitude: 5.0, frequency_hz: 0.1}
plant:
  parameters: rostock_like
  x0: {alpha_M: 1.0, alpha_P: 0.4, dp_Pa: 1.4e6, omega_M_rad_s: 29.0}
sensor: {sigma_dp_Pa: 3.0e4, sigma_omega_rad_s: 0.1}
estimator:
  initial_disturbances: {q_U_m3_s: 1.4e-6, tau_U_Nm: 7.0}
