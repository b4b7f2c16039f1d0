# Torque tracking (eq. 29-30) with a harmonic pump speed and load torque (paper
# V.A, Fig. 17). The load (5 +- 5 N m) needs a higher torque than the
# no-load scenario: the reference ramps between 14 and 17 N m, and the speed,
# set by torque minus load, swings across the range-1 boundary. When the load
# peaks in the first seconds the motor slows almost to a stop.
name: torque_harmonic
description: torque tracking, harmonic pump speed (700 +- 50 rpm) and load (5 +- 5 N m, 0.1 Hz)
objective: torque
duration_s: 60
settling_time_s: 2
reference:
  initial: 14
  segments:
    - {duration_s: 5, to: 14}
    - {duration_s: 20, to: 17}
    - {duration_s: 10, to: 17}
    - {duration_s: 20, to: 14}
pump_speed_rad_s: {offset: 73.3, amplitude: 5.2, frequency_hz: 0.1}
load_torque_Nm: {offset: 5.0, amplitude: 5.0, frequency_hz: 0.1}
plant:
  parameters: rostock_like
  x0: {alpha_M: 1.0, alpha_P: 0.4, dp_Pa: 1.4e6, omega_M_rad_s: 29.0}
sensor: {sigma_dp_Pa: 3.0e4, sigma_omega_rad_s: 0.1}
estimator:
  initial_disturbances: {q_U_m3_s: 1.4e-6, tau_U_Nm: 7.0}
