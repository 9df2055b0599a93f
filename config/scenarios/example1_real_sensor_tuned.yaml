# Tuned by `sliding-force tune config/tune/example1_real_sensor.yaml` from example1_real_sensor.yaml.
# Tuned: controller.delta, controller.phi, controller.Lambda, estimator.gamma, observer.damping (CMA-ES, seed 1, 16 generations of 10).
# Over 84 scenarios x 6 s: environment.stiffness: 100.0, 316.228, 1000.0, 3162.28, 10000.0, 31622.8, 100000.0; environment.damping: 0.0, 10.0, 30.0, 100.0; sensor.seed: 1, 2, 3; fixed: none.
# Cost per scenario: 1*steady_state_error_pct + 1*settling_time_s + 1*chattering_N (worse axis; diverged = infinite); worst case over the set:
#   tuned 1.109, hand design 3.152.
name: example1_real_sensor_tuned
description: Section 5.1's plant and uncertainty, a noisy, quantised, delayed sensor, at 1 kHz. Gains
  tuned by sliding-force tune (example1_real_sensor_gains).
arm:
  lengths: [1.0, 1.0]
  masses: [10.0, 10.0]
  mass_model: point
  gravity: [0.0, 0.0]
  initial_joint_positions: [0.0, 1.5707963267948966]
sensor:
  stiffness: [10000.0, 10000.0]
  angle: 0.0
  noise_std: 0.05
  quantum: 0.01
  delay_periods: 1
  seed: 1
environment:
  inertia: [[1.0, 0.0], [0.0, 1.0]]
  damping: [[0.0, 0.0], [0.0, 0.0]]
  stiffness_model: linear
  stiffness: [[1000.0, 0.0], [0.0, 1000.0]]
controller:
  K_e_hat: [[10000.0, 0.0], [0.0, 10000.0]]
  D_k: [[3.0, 0.0], [0.0, 3.0]]
  C_e_hat: [[0.0, 0.0], [0.0, 0.0]]
  D_c: [[0.0, 0.0], [0.0, 0.0]]
  H_e: [[1.0, 0.0], [0.0, 1.0]]
  N: [50.0, 50.0]
  Lambda: [797.681, 797.681]  # tuned (hand 5; bounds [1, 1000])
  G: [[35.0, 0.0], [0.0, 35.0]]
  delta: 31.8607  # tuned (hand 300; bounds [3, 3000])
  switching: saturation
  phi: [956.448, 956.448]  # tuned (hand 1000; bounds [100, 10000])
  bound: elementwise
  absorption: squared
  epsilon: 0.0001
  phi_rate: 100.0
observer:
  enabled: true
  force_noise: 0.0501
  force_drift: 3.0e-05
  delay_periods: 2
  damping: 1.25874  # tuned (hand 63; bounds [1, 300])
estimator:
  enabled: true
  gamma: 2510.57  # tuned (hand 400; bounds [40, 40000])
  normalised: true
  mu: 1.0e-08
  structure: diagonal
  start_time: 0.0
  bound_update: true
  filter_bandwidth: 30.0
  projection: true
  k_min: 10.0
  k_max: 1000000.0
  damping: true
reference:
  kind: ramp
  ramp_time: 1.0
  value: [10.0, 10.0]
  start: 0.0
simulation:
  control_rate: 1000.0
  integration_step: 0.0005
  actuation_delay_periods: 1
  duration: 10.0
claims:
  source: real-sensor goals at 1 kHz (issue 11)
  steady_state_error_pct: 0.03
  settling_time_s: 1.5
  chattering_pct: 0.4
  stiffness_error_pct: 1.0
