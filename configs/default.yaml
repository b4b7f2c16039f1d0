# The default campaign (README's main command): the paper's four scenarios
# (V.A) and its Table I study, for the paper's solver (as published and
# warm-started) and six others, a small robustness study over random
# plants, plus an open-loop problem set harvested from the same scenarios.
# The format is documented in configs/README.md.
campaign: default
output: output/default
seeds: [1]

controllers:
  # The paper's NMPC: 10 coordinate-wise Newton-Raphson sweeps from u = 0.
  - name: coordinate_newton_paper
    solver: coordinate_newton
    options: {sweeps: 10, initial_guess: zeros}
    warm_start: false
  # The same 10 sweeps, warm-started from the previous solution shifted
  # without its weakly determined last input (core/shift.hpp).
  - name: coordinate_newton_warm
    solver: coordinate_newton
    options: {sweeps: 10, initial_guess: warm_start}
    shift: drop_last
  # Projected Newton with its default Gauss-Newton Hessian, and with the exact one.
  - name: projected_newton
    solver: projected_newton
  - name: projected_newton_exact
    solver: projected_newton
    options: {hessian: exact}
  # Ceres' Levenberg-Marquardt on the stage residuals: "would Ceres do?"
  - name: ceres
    solver: ceres
  - name: ipopt
    solver: ipopt
  - name: nlopt_slsqp
    solver: nlopt
    options: {algorithm: LD_SLSQP}
  - name: nlopt_lbfgs
    solver: nlopt
    options: {algorithm: LD_LBFGS}

scenarios:
  - file: scenarios/velocity_constant.yaml
  - file: scenarios/velocity_harmonic.yaml
  - file: scenarios/torque_constant.yaml
  - file: scenarios/torque_harmonic.yaml
  # Table I once more without sensor noise: the discretisation's own effect.
  - file: scenarios/velocity_constant.yaml
    set: {name: velocity_constant_noise_free, sensor: {sigma_dp_Pa: 0, sigma_omega_rad_s: 0}}

experiments:
  - name: paper_scenarios
    scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
    controllers: all
  # Table I: the prediction model discretised three ways (the estimator
  # follows the controller's discretisation).
  - name: table_I
    scenarios: [velocity_constant, velocity_constant_noise_free]
    controllers: [coordinate_newton_paper, coordinate_newton_warm, projected_newton]
    sweep:
      discretisation: [euler, heun, rk4]

  # Robustness: 20 random plants (C_H and d_V within +-40 %, J_V, T_uP and
  # T_uM within +-20 %) against the nominal model, the fast controllers; the
  # full study is configs/robustness.yaml.
  - name: robustness
    scenarios: [velocity_constant, torque_constant]
    controllers: [coordinate_newton_warm, projected_newton]
    draws: 20

open_loop:
  repeats: 5
  controllers: all
  problem_sets:
    - name: harvested
      harvest:
        scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
        controller: projected_newton
        every: 50
