# Torque tracking (eq. 29-30), constant pump speed, no external load (paper
# V.A, Figs. 15-16). The reference ramps between 8 and 12 N m; with no load
# the speed follows the torque, and the higher torque drives the motor past
# the range-1 boundary.
name: torque_constant
description: torque tracking, constant pump speed 700 rpm, no load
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
pump_speed_rpm: 700
plant:
  parameters: rostock_like
  x0: {alpha_M: 1.0, alpha_P: 0.4, dp_Pa: 1.4e6, omega_M_rad_s: 29.0}
sensor: {sigma_dp_Pa: 3.0e4, sigma_omega_rad_s: 0.1}
estimator:
  initial_disturbances: {q_U_m3_s: 1.4e-6, tau_U_Nm: 7.0}
