# The problem sets of the solver's worst case (benchmarks/problem_sets/,
# counted per instance by scripts/instruction_counts.sh): every 50th step of
# closed-loop runs of projected_newton, each with the warm start it was
# given. N = 5 is the default campaign's harvest (the four scenarios, 92
# instances); N = 40 and 160 harvest velocity and torque tracking at
# constant pump speed (46 each). Regenerate with
#   build/release/benchmarks/hstbench run benchmarks/problem_sets/harvest.yaml -j 2
# then copy output/harvest/problem_sets/ps-*.json here under the set's name
# (scripts/harvest_problem_sets.sh does both; it took 16 minutes here).
# The committed sets were harvested on 2026-12-21 at commit 76a70e8, whose
# projected_newton used the Gauss-Newton Hessian alone.
campaign: harvest
output: output/harvest
seeds: [1]

controllers:
  - name: projected_newton_N5
    solver: projected_newton
  - name: projected_newton_N40
    solver: projected_newton
    horizon: 40
  - name: projected_newton_N160
    solver: projected_newton
    horizon: 160

scenarios:
  - file: ../../configs/scenarios/velocity_constant.yaml
  - file: ../../configs/scenarios/velocity_harmonic.yaml
  - file: ../../configs/scenarios/torque_constant.yaml
  - file: ../../configs/scenarios/torque_harmonic.yaml

# A campaign runs at least one experiment: the N = 5 harvest's closed loop once more.
experiments:
  - name: harvesting_loop
    scenarios: [velocity_constant]
    controllers: [projected_newton_N5]

open_loop:
  repeats: 1
  controllers: [projected_newton_N5]
  problem_sets:
    - name: harvested_N5
      harvest:
        scenarios: [velocity_constant, velocity_harmonic, torque_constant, torque_harmonic]
        controller: projected_newton_N5
        every: 50
    - name: harvested_N40
      harvest:
        scenarios: [velocity_constant, torque_constant]
        controller: projected_newton_N40
        every: 50
    - name: harvested_N160
      harvest:
        scenarios: [velocity_constant, torque_constant]
        controller: projected_newton_N160
        every: 50
