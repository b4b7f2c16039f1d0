# Why Euler fails here (issue 23): Table I's study (velocity_constant, the
# estimator's model held at RK4) with one factor changed at a time, then a
# map over the two numbers that set one explicit Euler step's amplification
# of the pressure/speed mode, omega_n Ts and its damping ratio zeta
# (|1 + lambda Ts| > 1 whenever zeta < omega_n Ts / 2; rostock_like has
# omega_n Ts = 0.58, zeta = 0.0065). C_H and J_V of plant and model move
# both without changing any steady state: omega_n ~ 1/sqrt(C_H J_V),
# zeta ~ d_V sqrt(C_H / J_V). docs/findings.md ("Why Euler fails here") gives the
# answer; `hstbench report` draws the map.
campaign: euler
output: output/euler
seeds: [1, 2, 3]

controllers:
  - name: projected_newton
    solver: projected_newton

scenarios:
  - file: scenarios/velocity_constant.yaml
    set: {name: velocity_constant_table_I, estimator: {discretisation: rk4}}

experiments:
  # The stage at which an input first reaches omega_M: with Euler u_k moves
  # alpha at x_k, dp at x_k+1 and omega only at x_k+2, so at N = 5 the last
  # two inputs act through the w3, w4 terms alone. A longer horizon gives
  # every input stages that see its effect on omega (and more amplification).
  - name: euler_horizon
    scenarios: [velocity_constant_table_I]
    controllers: [projected_newton]
    sweep:
      discretisation: [euler, heun]
      horizon: [5, 10, 20]
  # The estimator: its own model, and no sensor noise, the controller on Euler.
  - name: euler_estimator
    scenarios: [velocity_constant_table_I]
    controllers: [projected_newton]
    sweep:
      discretisation: [euler]
      scenario.estimator.discretisation: [euler, heun, rk4]
      scenario.sensor: [{label: noisy, value: {sigma_dp_Pa: 3.0e4, sigma_omega_rad_s: 0.1}},
                        {label: noise_free, value: {sigma_dp_Pa: 0, sigma_omega_rad_s: 0}}]
  # Damping and stiffness: omega_n Ts in {0.14, 0.29, 0.58, 1.15} x zeta in
  # {0.0065, 0.02, 0.065}, each discretisation. Higher zeta this way (0.2,
  # 0.5: C_H 30 to 150 times larger) slows the pressure build-up until every
  # discretisation loses the reference.
  - name: euler_map
    scenarios: [velocity_constant_table_I]
    controllers: [projected_newton]
    sweep:
      discretisation: [euler, heun, rk4]
      parameter_set:
        - {label: wTs0.14_z0.0065, value: {set: rostock_like, C_H: 6e-12, J_V: 0.8}}
        - {label: wTs0.14_z0.02, value: {set: rostock_like, C_H: 1.8e-11, J_V: 0.2667}}
        - {label: wTs0.14_z0.065, value: {set: rostock_like, C_H: 6e-11, J_V: 0.08}}
        - {label: wTs0.29_z0.0065, value: {set: rostock_like, C_H: 3e-12, J_V: 0.4}}
        - {label: wTs0.29_z0.02, value: {set: rostock_like, C_H: 9e-12, J_V: 0.1333}}
        - {label: wTs0.29_z0.065, value: {set: rostock_like, C_H: 3e-11, J_V: 0.04}}
        - {label: wTs0.58_z0.0065, value: {set: rostock_like, C_H: 1.5e-12, J_V: 0.2}}
        - {label: wTs0.58_z0.02, value: {set: rostock_like, C_H: 4.5e-12, J_V: 0.06667}}
        - {label: wTs0.58_z0.065, value: {set: rostock_like, C_H: 1.5e-11, J_V: 0.02}}
        - {label: wTs1.15_z0.0065, value: {set: rostock_like, C_H: 7.5e-13, J_V: 0.1}}
        - {label: wTs1.15_z0.02, value: {set: rostock_like, C_H: 2.25e-12, J_V: 0.03333}}
        - {label: wTs1.15_z0.065, value: {set: rostock_like, C_H: 7.5e-12, J_V: 0.01}}
