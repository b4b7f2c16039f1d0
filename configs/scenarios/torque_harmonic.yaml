# Torque tracking (eq. 29-30) with a harmonic pump speed and load torque (paper
# V.A, Figs. 13-17). The reference ramps between 8 and 12 N m; with no load
# the speed follows the torque, and the higher torque drives the motor past
# the range-1 boundary.
name: torque_harmonic
description: torque tracking, harmonic pump speed (700 +- 50 rpm) and load (5 +- 5 N m, 0.1 Hz)
objective: torque
duration_s: 60
settling_time_s: 2
reference:
  initial: 8
  segments:
    - {duration_s: 5, to: 8}
    - {duration_s: 20, to: 12}
    - {duration_s: 10, to: 12}
    - {duration_s: 20, to: 8}
pump_speed_rad_s: {offset: 73.3, amplitude: 5.2, frequency_hz: 0.1}
load_torque_Nm: {offset: 5.0, amplitude: 5.0, frequency_hz: 0.1}
plant:
  parameters: rostock_like
  x0: {alpha_M: 1.0, alpha_P: 0.4, dp_Pa: 1.4e6, omega_M_rad_s: 29.0}
sensor: {sigma_dp_Pa: 3.0e4, sigma_omega_rad_s: 0.1}
estimator:
  initial_disturbances: {q_U_m3_s: 1.4e-6, tau_U_Nm: 7.0}
