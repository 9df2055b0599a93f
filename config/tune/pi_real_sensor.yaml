# Issue 23 (item 6): the explicit PI force controller tuned as the sliding design was, over
# the same set, sensor and timing: config/tune/example1_real_sensor.yaml's 7 x 4 stiffness x
# damping map of config/sweeps/real_sensor.yaml with the realistic sensor (0.05 N noise,
# 0.01 N quantum, one sample of delay, the one-period actuation delay declared) and three
# noise seeds; the same cost, the default constraints (effort and ẋ_e peak-to-peak no worse
# than the hand gains' in every scenario where those stay bounded). PI reads the raw sensor
# (no observer): that is the law as it is used. The result goes into the maps
# (docs/robustness.md, "Realistic sensor") beside the sliding design.
name: pi_real_sensor
base: ../scenarios/example1_real_sensor.yaml
duration: 6.0
window: 1.0
fixed: {controller.type: pi}
scenarios:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
  sensor.seed: [1, 2, 3]
params:
  pi.K_p: {bounds: [0.05, 20.0], scale: log}
  pi.K_i: {bounds: [0.5, 200.0], scale: log}
  pi.K_v: {bounds: [5.0, 2000.0], scale: log}
cost: {steady_state_error_pct: 1.0, settling_time_s: 1.0, chattering_N: 1.0}
optimizer: {popsize: 10, generations: 16, sigma0: 0.25, seed: 1}
margin: {bracket: [0.1, 10.0], steps: 3}
