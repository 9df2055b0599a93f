# Issue 23 (item 6): admittance control tuned as the sliding design was, over the same set,
# sensor and timing (see config/tune/pi_real_sensor.yaml): its virtual mass and damping and
# the inner Cartesian PD's gains. The result goes into the maps (docs/robustness.md,
# "Realistic sensor") beside the sliding design.
name: admittance_real_sensor
base: ../scenarios/example1_real_sensor.yaml
duration: 6.0
window: 1.0
fixed: {controller.type: admittance}
scenarios:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
  sensor.seed: [1, 2, 3]
params:
  admittance.mass: {bounds: [0.05, 500.0], scale: log}
  admittance.damping: {bounds: [5.0, 2000.0], scale: log}
  admittance.K_pd: {bounds: [5.0, 20000.0], scale: log}
  admittance.K_dd: {bounds: [2.0, 400.0], scale: log}
cost: {steady_state_error_pct: 1.0, settling_time_s: 1.0, chattering_N: 1.0}
# The hand design's own effort and ẋ_e peak-to-peak (the default constraint, factor 1) left
# no candidate feasible over this set (tuned = hand, worst cost 19.26); 20 % above them:
constraints: {effort_pp_Nm: {hand: 1.2}, environment_velocity_pp: {hand: 1.2}}
optimizer: {popsize: 10, generations: 16, sigma0: 0.25, seed: 1}
margin: {bracket: [0.1, 10.0], steps: 3}
