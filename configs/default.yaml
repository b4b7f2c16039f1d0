# The default campaign (README's main command): the paper's four scenarios
# (V.A) for the paper's solver (as published, warm-started and restarted
# from the previous solution) and six others; the paper's method at several
# iteration budgets; the paper's method and projected_newton in single
# precision; its Table I study with the estimator held fixed; a
# stiffness study; an input-rate penalty for the exact solver on torque; a
# small robustness study over random plants; plus an
# open-loop problem set harvested from the same scenarios.
# The format is documented in configs/README.md.
campaign: default
output: output/default
# Eight sensor-noise seeds for every nominal experiment with a verdict, so
# that its equivalence bounds can decide (docs/results.md, "The verdict").
seeds: [1, 2, 3, 4, 5, 6, 7, 8]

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
  # The other reading of the listing: u_opt kept from the previous sample, unshifted.
  - name: coordinate_newton_previous
    solver: coordinate_newton
    options: {sweeps: 10, initial_guess: previous}
  # The two fast solvers in single precision (precision.hpp): a controller
  # whose FPU has no double (Cortex-M4F class) runs these.
  - name: coordinate_newton_paper_single
    solver: coordinate_newton
    options: {sweeps: 10, initial_guess: zeros, precision: single}
    warm_start: false
  - name: projected_newton_single
    solver: projected_newton
    options: {precision: single}
  # Processor in the loop (docs/embedded.md): the whole controller, the UKF
  # included, on a target under QEMU, the plant on the host. Each target's
  # pick (the FPU's precision) and the paper's method.
  - name: projected_newton_single_m4f
    solver: projected_newton
    options: {precision: single}
    target: cortex-m4f
  - name: coordinate_newton_paper_single_m4f
    solver: coordinate_newton
    options: {sweeps: 10, initial_guess: zeros, precision: single}
    warm_start: false
    target: cortex-m4f
  - name: projected_newton_m7
    solver: projected_newton
    target: cortex-m7
  - name: coordinate_newton_paper_m7
    solver: coordinate_newton
    options: {sweeps: 10, initial_guess: zeros}
    warm_start: false
    target: cortex-m7
  # The picks with a cap that makes the worst-case bound useful: over
  # paper_scenarios' 38,400 steps projected_newton took at most 9 iterations
  # in single precision and 18 in double (2026-12-24). Each beside its host
  # twin, for the cap's closed-loop effect and the agreement.
  - name: projected_newton_single_cap10
    solver: projected_newton
    options: {precision: single, max_iterations: 10}
  - name: projected_newton_single_cap10_m4f
    solver: projected_newton
    options: {precision: single, max_iterations: 10}
    target: cortex-m4f
  - name: projected_newton_cap20
    solver: projected_newton
    options: {max_iterations: 20}
  - name: projected_newton_cap20_m7
    solver: projected_newton
    options: {max_iterations: 20}
    target: cortex-m7
  # N = 20, the Riccati step, in storage allocated at the set-up.
  - name: projected_newton_single_n20
    solver: projected_newton
    options: {precision: single}
    horizon: 20
  - name: projected_newton_single_n20_m4f
    solver: projected_newton
    options: {precision: single}
    horizon: 20
    target: cortex-m4f
  - name: projected_newton_n20
    solver: projected_newton
    horizon: 20
  - name: projected_newton_n20_m7
    solver: projected_newton
    horizon: 20
    target: cortex-m7
  # Capped at 5, where the cap binds: the M4F's pessimistic bound fits 50 %
  # of Ts = 50 ms (cap 10's does not), the M7's would fit Ts = 10 ms.
  - name: projected_newton_single_cap5
    solver: projected_newton
    options: {precision: single, max_iterations: 5}
  - name: projected_newton_single_cap5_m4f
    solver: projected_newton
    options: {precision: single, max_iterations: 5}
    target: cortex-m4f
  - name: projected_newton_cap5
    solver: projected_newton
    options: {max_iterations: 5}
  - name: projected_newton_cap5_m7
    solver: projected_newton
    options: {max_iterations: 5}
    target: cortex-m7
  # Projected Newton with its default hybrid Hessian (Gauss-Newton, then the exact one
  # where Gauss-Newton converges slowly), and with the exact one alone.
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
  # Table I compares prediction models: the estimator keeps one model (RK4)
  # whatever the controller's discretisation, with and without sensor noise.
  - file: scenarios/velocity_constant.yaml
    set: {name: velocity_constant_table_I, estimator: {discretisation: rk4}}
  - file: scenarios/velocity_constant.yaml
    set:
      name: velocity_constant_noise_free
      sensor: {sigma_dp_Pa: 0, sigma_omega_rad_s: 0}
      estimator: {discretisation: rk4}

experiments:
  - name: paper_scenarios
    scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
    controllers: [coordinate_newton_paper, coordinate_newton_warm, coordinate_newton_previous,
                  projected_newton, nlopt_slsqp, coordinate_newton_paper_single,
                  projected_newton_single]
  # The controllers on the targets, one seed: each run beside the host's run
  # of the same configuration and seed (paper_scenarios' seed 1).
  - name: processor_in_the_loop
    scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
    controllers: [projected_newton_single_m4f, coordinate_newton_paper_single_m4f,
                  projected_newton_m7, coordinate_newton_paper_m7,
                  projected_newton_single_cap10, projected_newton_single_cap10_m4f,
                  projected_newton_cap20, projected_newton_cap20_m7,
                  projected_newton_single_cap5, projected_newton_single_cap5_m4f,
                  projected_newton_cap5, projected_newton_cap5_m7]
    seeds: [1]
  # The same at N = 20 on both targets (5 to 8 s a run under QEMU), on one
  # scenario of each objective.
  - name: processor_in_the_loop_n20
    scenarios: [velocity_constant, torque_constant]
    controllers: [projected_newton_single_n20, projected_newton_single_n20_m4f,
                  projected_newton_n20, projected_newton_n20_m7]
    seeds: [1]
  # Ceres, at 3 to 5 ms a solve, on two scenarios. projected_newton_exact and
  # nlopt_lbfgs reach projected_newton's optimum (the same mean tracking to
  # three digits on all four scenarios, five seeds, 2026-12-21): they are in
  # the open loop only.
  - name: ceres_closed_loop
    scenarios: [velocity_constant, torque_constant]
    controllers: [ceres]
  # Ipopt reaches the same verified optimum as projected_newton at every step
  # (the same tracking to the last digit) at 6 to 12 ms a solve: eight seeds
  # of it would double the campaign. One seed on two scenarios shows its
  # closed-loop timing; the verdicts list it as not ranked (1 of the 8
  # shared runs). Ipopt is in the open loop.
  - name: ipopt_closed_loop
    scenarios: [velocity_constant, torque_constant]
    controllers: [ipopt]
    seeds: [1]
  # The paper does not state i_max: its method and the warm sweeps at two
  # more budgets, projected Newton at two, one seed each, for the accuracy
  # against compute figure (not ranked: 1 of the 8 shared runs). Budget 10
  # is paper_scenarios' own run. Budgets 100 and 300 decided nothing (the
  # sweeps track no better beyond 30) and took half the campaign's time.
  - name: iteration_budgets
    scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
    controllers: [coordinate_newton_paper, coordinate_newton_warm]
    seeds: [1]
    sweep:
      iterations: [3, 30]
  - name: projected_newton_budgets
    scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
    controllers: [projected_newton]
    seeds: [1]
    sweep:
      iterations: [1, 2]

  # Table I: the prediction model discretised three ways, the estimator's
  # model fixed (RK4), the campaign's eight seeds for a confidence interval.
  - name: table_I
    scenarios: [velocity_constant_table_I]
    controllers: [coordinate_newton_paper, coordinate_newton_warm, projected_newton]
    sweep:
      discretisation: [euler, heun, rk4]
  # Without sensor noise the seed changes nothing: one seed.
  - name: table_I_noise_free
    scenarios: [velocity_constant_noise_free]
    controllers: [coordinate_newton_paper, coordinate_newton_warm, projected_newton]
    seeds: [1]
    sweep:
      discretisation: [euler, heun, rk4]

  # Stiffness: C_H and J_V of plant and model scaled together by k moves the
  # pressure/speed mode to omega_n = 11.5 rad/s / k (omega_n Ts = 0.58 / k).
  # The nominal rig (k = 1) is table_I's projected_newton, not run again.
  - name: stiffness
    scenarios: [velocity_constant_table_I]
    controllers: [projected_newton]
    seeds: [1, 2, 3]
    sweep:
      discretisation: [euler, heun, rk4]
      parameter_set:
        - {set: rostock_like, C_H: 6.0e-12, J_V: 0.8}      # k = 4
        - {set: rostock_like, C_H: 3.0e-12, J_V: 0.4}      # k = 2
        - {set: rostock_like, C_H: 2.12e-12, J_V: 0.283}   # k = 1.41
        - {set: rostock_like, C_H: 1.06e-12, J_V: 0.141}   # k = 0.71
        - {set: rostock_like, C_H: 0.75e-12, J_V: 0.1}     # k = 0.5

  # The formulation as a lever (configs/formulation.yaml is the full grid):
  # projected_newton with an input-rate penalty on both inputs, on the
  # nominal plant and the robustness study's 20 random plants.
  - name: input_rate
    scenarios: [torque_constant]
    controllers: [projected_newton]
    sweep: &input_rate
      cost.weights: [{label: rate_1e8, value: {w_du_M: 1e8, w_du_P: 1e8}}]
  - name: input_rate_random_plants
    scenarios: [torque_constant]
    controllers: [projected_newton]
    draws: 20
    seeds: [1]
    sweep: *input_rate

  # Robustness: 20 random plants (C_H and d_V within +-40 %, J_V, T_uP and
  # T_uM within +-20 %) against the nominal model, the fast controllers; the
  # full study is configs/robustness.yaml.
  - name: robustness
    scenarios: [velocity_constant, torque_constant]
    controllers: [coordinate_newton_warm, projected_newton]
    draws: 20
    seeds: [1]

open_loop:
  repeats: 5
  controllers: all
  problem_sets:
    - name: harvested
      harvest:
        scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
        controller: projected_newton
        every: 50
