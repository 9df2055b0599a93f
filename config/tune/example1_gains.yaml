# Worst-case tuning of example 1's robust term (δ, φ) and estimator gain (γ) over a small
# stiffness x damping set with sensor noise and two noise seeds (docs/sweeps.md, "Tuning").
# An example of the format: the realistic-sensor scenario of issue 11 will replace the base.
name: example1_gains
base: ../scenarios/example1.yaml
duration: 4.0
window: 1.0
fixed: {sensor.noise_std: 0.02}
scenarios:
  environment.stiffness: {log: [3.0e2, 3.0e3], n: 3}
  environment.damping: [0.0, 20.0]
  sensor.seed: [1, 2]
params:
  controller.delta: {bounds: [30.0, 3000.0], scale: log}
  controller.phi: {bounds: [100.0, 10000.0], scale: log}
  estimator.gamma: {bounds: [40.0, 4000.0], scale: log}
cost: {steady_state_error_pct: 1.0, settling_time_s: 1.0, chattering_N: 1.0}
optimizer: {popsize: 8, generations: 12, sigma0: 0.25, seed: 1}
margin: {bracket: [0.1, 10.0], steps: 5}
