# The formulation as a lever (issue 23): does the exact optimum, with an
# input-rate penalty and a longer horizon, match or beat the paper's method
# (10 warm-started sweeps at N = 5, which stop above the optimum)? On the
# paper's constant-pump scenarios, nominal plant with five sensor seeds and
# 20 random plants (the robustness study's spread) with one. The weights
# are in the units of J (inputs are normalised): torque's w1 is 4.5e7, the
# velocity's 8e4, so the grids differ. `hstbench report output/formulation`
# gives each scenario's verdict by the closed-loop cost and by tracking;
# docs/findings.md ("The formulation") quotes the answer.
campaign: formulation
output: output/formulation
seeds: [1, 2, 3, 4, 5]

controllers:
  - name: coordinate_newton_warm
    solver: coordinate_newton
    options: {sweeps: 10, initial_guess: warm_start}
    shift: drop_last
  - name: projected_newton
    solver: projected_newton

scenarios:
  - file: scenarios/torque_constant.yaml
  - file: scenarios/velocity_constant.yaml

experiments:
  - name: paper_method
    scenarios: [torque_constant, velocity_constant]
    controllers: [coordinate_newton_warm]
  - name: paper_method_random_plants
    scenarios: [torque_constant, velocity_constant]
    controllers: [coordinate_newton_warm]
    draws: 20
    seeds: [1]
  - name: torque_formulations
    scenarios: [torque_constant]
    controllers: [projected_newton]
    sweep: &torque_grid
      horizon: [5, 10, 20]
      cost.weights.w_du_M: [0, 1e6, 1e7, 1e8]
      cost.weights.w_du_P: [0, 1e7, 1e8]
  - name: torque_formulations_random_plants
    scenarios: [torque_constant]
    controllers: [projected_newton]
    draws: 20
    seeds: [1]
    sweep: *torque_grid
  - name: velocity_formulations
    scenarios: [velocity_constant]
    controllers: [projected_newton]
    sweep: &velocity_grid
      horizon: [5, 10, 20]
      cost.weights.w_du_M: [0, 1e4, 1e5]
      cost.weights.w_du_P: [0, 1e5, 1e6]
  - name: velocity_formulations_random_plants
    scenarios: [velocity_constant]
    controllers: [projected_newton]
    draws: 20
    seeds: [1]
    sweep: *velocity_grid
