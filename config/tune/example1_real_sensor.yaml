# Issue 14's tuning goal: example1_real_sensor's robust term (δ, φ) and estimator gain (γ)
# for the worst case over the 7 x 4 stiffness x damping map of config/sweeps/real_sensor.yaml
# with the design's realistic sensor (0.05 N noise, 0.01 N quantum, one sample of delay) and
# three noise seeds: 84 scenarios per design (docs/sweeps.md, "Tuning").
name: example1_real_sensor_gains
base: ../scenarios/example1_real_sensor.yaml
duration: 6.0
window: 1.0
scenarios:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
  sensor.seed: [1, 2, 3]
params:
  controller.delta: {bounds: [30.0, 3000.0], scale: log}
  controller.phi: {bounds: [100.0, 10000.0], scale: log}
  estimator.gamma: {bounds: [40.0, 4000.0], scale: log}
cost: {steady_state_error_pct: 1.0, settling_time_s: 1.0, chattering_N: 1.0}
optimizer: {popsize: 8, generations: 10, sigma0: 0.25, seed: 1}
margin: {bracket: [0.1, 10.0], steps: 4}
