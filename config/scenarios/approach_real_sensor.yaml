# Example 1's plant, environment and realistic sensor (example1_real_sensor.yaml) from free
# space (issue 25): the surface is 5 mm away on both axes, the controller is told 3 mm, and
# the task approaches at 20 mm/s, slowing to 5 mm/s near the told surface, detects the
# contact from the force, locates the surface and hands over to the real-sensor law.
# Changes from example1_real_sensor.yaml are marked "approach"; docs/contact.md measures them.
name: approach_real_sensor
description: Example 1 on a realistic sensor, approaching a surface 5 mm away that it is told is 3 mm away.
arm:
  lengths: [1.0, 1.0]              # published
  masses: [10.0, 10.0]             # published
  mass_model: point                # chosen
  gravity: [0.0, 0.0]              # chosen: horizontal plane
  initial_joint_positions: [0.0, 1.5707963267948966]   # chosen
sensor:
  stiffness: [1.0e4, 1.0e4]        # published K_so
  angle: 0.0                       # chosen (R = I)
  noise_std: 0.05                  # real sensor: white noise (N), a small wrist F/T sensor
  quantum: 0.01                    # real sensor: quantisation (N)
  delay_periods: 1                 # real sensor: electronics and bus, one sample
  seed: 1
environment:
  inertia: [[1.0, 0.0], [0.0, 1.0]]            # published H_e
  damping: [[0.0, 0.0], [0.0, 0.0]]            # published: damping neglected
  stiffness_model: linear
  stiffness: [[1.0e3, 0.0], [0.0, 1.0e3]]      # published K_e
  contact: unilateral              # approach: a surface the tool can leave (only pushes)
  surface: [0.005, 0.005]          # approach: 5 mm from the tool's start on both axes
controller:
  K_e_hat: [[1.0e4, 0.0], [0.0, 1.0e4]]        # published
  D_k: [[3.0, 0.0], [0.0, 3.0]]                # published
  C_e_hat: [[0.0, 0.0], [0.0, 0.0]]
  D_c: [[0.0, 0.0], [0.0, 0.0]]
  H_e: [[1.0, 0.0], [0.0, 1.0]]
  N: [50.0, 50.0]                  # published
  Lambda: [5.0, 5.0]               # real sensor: example 2's published rate (was 1.5)
  G: [[35.0, 0.0], [0.0, 35.0]]    # published
  delta: 3000.0                    # real sensor: reaching gain K_s N T / delta = 1/6, as example 2 (300: 1.67, docs/real_sensor.md)
  switching: saturation            # 1 kHz: boundary layer instead of sgn
  phi: [1000.0, 1000.0]            # 1 kHz: boundary-layer width (N/s)
  bound: elementwise               # eq. 16 (identical to the paper's for diagonal matrices)
  absorption: "off"                # approach: eq. 18 off (at the impact it adds effort spikes, docs/paper_notes.md)
  epsilon: 1.0e-4                  # 1 kHz: regularises eq. 18 at w = 0
  phi_rate: 100.0                  # real sensor: layer widens with the robust term (1/s)
observer:
  enabled: true                    # real sensor: contact Kalman filter, model-based signals
  force_noise: 0.0501              # real sensor: sqrt(0.05^2 + 0.01^2/12) N
  force_drift: 3.0e-5              # real sensor: environment-force random walk (N^2/s)
  delay_periods: 2                 # real sensor: predict across the loop's delay (sensor 1 + actuation 1)
  damping: 63.0                    # real sensor: damps the environment mode (N s/m)
estimator:
  enabled: true
  gamma: 400.0                     # 1 kHz: normalised rate (1/s)
  normalised: true                 # 1 kHz: gradient / (mu + |x_e|^2)
  mu: 1.0e-8                       # real sensor: normalisation floor (m^2)
  structure: diagonal
  start_time: 0.0
  bound_update: true
  filter_bandwidth: 30.0           # real sensor: filtered regressors (rad/s)
  projection: true                 # real sensor: K_hat_e eigenvalues kept in [k_min, k_max]
  k_min: 10.0
  k_max: 1.0e6
  damping: true                    # real sensor: least-squares C_e_hat beside K_hat_e (observer, injection)
reference:
  kind: ramp                       # 1 kHz: smooth ramp
  ramp_time: 1.0
  value: [10.0, 10.0]              # chosen
  start: 0.0
simulation:
  control_rate: 1000.0
  integration_step: 5.0e-4
  actuation_delay_periods: 1       # real arm: the effort of sample k acts from tick k+1 (a digital loop's period)
  duration: 6.0
safety:
  max_effort: [50.0, 50.0]         # approach: a drive's torque limit (N m), never reached here
approach:                          # docs/contact.md; every value below is the default but the first five
  enabled: true
  surface: [0.003, 0.003]          # the controller is told 3 mm: the surface is 2 mm further
  speed: 0.02                      # 20 mm/s far from the told surface ...
  contact_speed: 0.005             # ... 5 mm/s from slow_distance before it (here: from the start)
  search: 0.02                     # gives up 20 mm (along the approach) past the told surface
  slow_distance: 0.0045            # covers a surface up to 3 mm nearer on both axes (4.2 mm along)
  accel_time: 0.3
  threshold: 1.0
  touch_level: 0.2
  touch_on_arm: true
  debounce: 3
  handover_time: 0.5
  handover_rate: true
  start_moving: true
  seed_stiffness: true
  estimate_after: 0.3
  refine_time: 0.2
  fade_time: 0.02
  release_level: 0.3
  hold_estimate: 0.5
claims:
  source: "contact goals (issue 25) and the real-sensor set-point goals (issue 11)"
  window_s: 1.0
  contact_overshoot_pct: 20.0
  contact_bounces: 0
  contact_settling_s: 1.5
  steady_state_error_pct: 0.03
  chattering_pct: 0.4
  environment_velocity_pp: 2.0e-4
  stiffness_error_pct: 1.0
