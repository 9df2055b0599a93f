# Issue 14's tuning goal: example1_real_sensor's robust term (δ, φ), sliding-surface gain (Λ),
# estimator gain (γ) and the observer's injected damping for the worst case over the 6 x 4
# stiffness x damping map of config/sweeps/real_sensor.yaml with the design's realistic sensor
# (0.05 N noise, 0.01 N quantum, one sample of delay) and three noise seeds: 72 scenarios per
# design (docs/sweeps.md, "Tuning"). The first search (δ, φ, γ only) ended with δ and γ at
# their bounds; theirs are wider here and Λ and the observer's damping are searched too.
# controller.phi_rate is not searched (φ, the layer's floor, is). The result and its
# measurements: docs/sweeps.md (since 2026-12-21 it returns the hand design: no file shipped).
name: example1_real_sensor_gains
base: ../scenarios/example1_real_sensor.yaml
duration: 6.0
window: 1.0
# The set stops at 3.16·10⁴ N/m: since issue 23's steps 11–14 the hand design diverges at
# 10⁵ N/m (K̂_e(0) ten times too soft there; docs/robustness.md), and so did every one of the
# first 80 candidates of a search over the full map (2026-12-21), so no design was feasible.
scenarios:
  environment.stiffness: {log: [1.0e2, 3.16227766e4], n: 6}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
  sensor.seed: [1, 2, 3]
params:
  controller.delta: {bounds: [3.0, 3000.0], scale: log}
  controller.phi: {bounds: [100.0, 10000.0], scale: log}
  controller.Lambda: {bounds: [1.0, 1000.0], scale: log}
  estimator.gamma: {bounds: [40.0, 40000.0], scale: log}
  observer.damping: {bounds: [1.0, 300.0], scale: log}
cost: {steady_state_error_pct: 1.0, settling_time_s: 1.0, chattering_N: 1.0}
optimizer: {popsize: 10, generations: 16, sigma0: 0.25, seed: 1}
margin: {bracket: [0.1, 10.0], steps: 3}
