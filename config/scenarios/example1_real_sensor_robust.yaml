# Example 1's real-sensor design (example1_real_sensor.yaml) made to survive a stated model
# error (issue 24, docs/real_sensor.md "Model error"). It is designed for, and measured
# against (tools/model_error_table.py), the truth differing from what the controller
# believes by:
#   - the tool inertia H_e: x0.5 ... x3 of controller.H_e (estimated on line, kept in x0.25 ... x4);
#   - the link masses: +-20 %, and a payload of 0 ... 2 kg at the tool the model lacks;
#   - joint friction: Coulomb up to 1 N m and viscous up to 0.5 N m s/rad per joint, unmodelled;
#   - a first-order torque lag of the drives up to 2 ms (5 ms measured too), unmodelled.
# The changes over example1_real_sensor.yaml are marked "model error"; it has that design's
# tracking steps 11-14 too (issue 23). What the margin costs with model = truth (this file as
# it is; seeds 1-3, 2026-12-21): steady-state error 0.0121 % instead of 0.0102 %, p-p 0.108 %
# instead of 0.101 %, settling 0.88 s, x_e' p-p 0.128 instead of 0.119 mm/s
# (docs/real_sensor.md, "Model error"). Not meant for a much
# noisier sensor: at 0.5 N the inertia estimate lets the stiffest environments diverge.
name: example1_real_sensor_robust
description: Example 1's real-sensor design with an on-line tool inertia and a joint disturbance observer, for a stated model error.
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
  absorption: squared              # eq. 18 with ||w||^2 (ERRATA 2)
  epsilon: 1.0e-4                  # 1 kHz: regularises eq. 18 at w = 0
  phi_rate: 100.0                  # real sensor: layer widens with the robust term (1/s)
observer:
  enabled: true                    # real sensor: contact Kalman filter, model-based signals
  force_noise: 0.0501              # real sensor: sqrt(0.05^2 + 0.01^2/12) N
  force_drift: 3.0e-5              # real sensor: environment-force random walk (N^2/s)
  delay_periods: 2                 # real sensor: predict across the loop's delay (sensor 1 + actuation 1)
  damping: 63.0                    # real sensor: damps the environment mode (N s/m)
  input_ramp: true                 # real sensor: x_r over the period as a ramp in the filter's discretisation (no velocity bias)
  model_change_variance: true      # real sensor: a 1 % move of K_hat_e or C_hat_e inflates f_e's variance by its effect
  reference_model: true            # real sensor: damping on x_e' relative to the reference's own environment motion (tracking)
  reference_damping: 3.0           # real sensor: the reference model's free motion damped by 3 N s/m at least, C_e_hat included
  reference_stiffness_time: 0.1    # real sensor: the reference model's K_hat_e lags the estimator's by 0.1 s (s)
  reference_absorption: true       # real sensor: eq. 18 absorbs the robot's motion relative to the reference's
  disturbance_bandwidth: 30.0      # model error: joints' disturbance observer (rad/s): friction, arm model, lag
  disturbance_deadband: 0.01       # model error: ... compensated beyond +-0.01 N m (about its noise at rest)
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
  inertia: true                    # model error: the same least squares identifies H_e_hat (law, observer, predictor)
  inertia_range: [0.25, 4.0]       # model error: H_e_hat kept within these factors of controller.H_e
reference:
  kind: ramp                       # 1 kHz: smooth ramp
  ramp_time: 1.0
  value: [10.0, 10.0]              # chosen
  start: 0.0
simulation:
  control_rate: 1000.0
  integration_step: 5.0e-4
  actuation_delay_periods: 1       # real arm: the effort of sample k acts from tick k+1 (a digital loop's period)
  duration: 10.0
claims:
  source: "real-sensor goals at 1 kHz (issue 11), kept under issue 24's model errors"
  steady_state_error_pct: 0.03
  settling_time_s: 1.5
  chattering_pct: 0.4
  stiffness_error_pct: 1.0
  environment_velocity_pp: 2.0e-4
