# The full robustness study: 200 random plants (C_H and d_V within +-40 %,
# J_V, T_uP and T_uM within +-20 %, against the nominal model in every
# controller) x every controller of the default campaign x the paper's four
# scenarios: 6400 runs. Measured on 2 draws (2026-12-22): 64 s of run time
# per draw, 46 of them Ipopt's, so about 3.6 hours of run time, and at least
# 2.6 hours wall in one process (Ipopt's runs are serialised: MUMPS is not
# reentrant). The natural cluster job:
# hstbench slurm configs/robustness.yaml --shards 32 -o /shared/robustness
# (docs/usage.md, "Running on a Slurm cluster").
campaign: robustness
output: output/robustness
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

experiments:
  - name: robustness
    draws: 200
