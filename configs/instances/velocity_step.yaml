# One NMPC step of the paper's velocity-tracking problem (V.A.1): the HST
# runs in range 1 at 40 rad/s and the reference ramps towards range 2.
parameters: rostock_like
objective: velocity
horizon: 5
sampling_time_s: 0.05
discretisation: heun
pump_speed_rpm: 700
x0: {alpha_M: 1.0, alpha_P: 0.55, dp_Pa: 1.6e6, omega_M_rad_s: 40.0}
disturbances: {q_U_m3_s: 1.6e-6, tau_U_Nm: 7.0}
reference: [41, 42, 43, 44, 45]
solver:
  name: coordinate_newton
  options: {sweeps: 10, perturbation: 1.0e-4}
