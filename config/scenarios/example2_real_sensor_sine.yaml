# example2_real_sensor.yaml (see there for every value) asked to follow a moving force: a 2 N,
# 1 Hz sine on 10 N, faded in over the first second; claims over the last 5 s (issue 23).
name: example2_real_sensor_sine
description: example2_real_sensor following a 2 N, 1 Hz sine on 10 N.
arm:
  lengths: [1.0, 1.0]
  masses: [10.0, 10.0]
  mass_model: point                # chosen
  gravity: [0.0, 0.0]              # chosen
  initial_joint_positions: [0.0, 1.5707963267948966]   # chosen
sensor:
  stiffness: [1.0e4, 1.0e4]
  angle: 0.0
  noise_std: 0.05                  # real sensor: white noise (N)
  quantum: 0.01                    # real sensor: quantisation (N)
  delay_periods: 1                 # real sensor: electronics and bus, one sample
  seed: 1
environment:
  inertia: [[1.0, 0.0], [0.0, 1.0]]            # published H_e
  damping: [[3.0, -1.0], [-1.0, 3.0]]          # published C_e
  stiffness_model: saturating                  # published f(x) on the diagonal
  slope: 5.0e5
  knee: 2.0e-3
  plateau: 500.0
  coupling: -10.0
controller:
  K_e_hat: [[1.0e4, -15.0], [-15.0, 1.0e4]]    # published
  D_k: [[25.0, 2.0], [2.0, 25.0]]              # published
  C_e_hat: [[1.5, -1.0], [-1.0, 1.5]]          # published (unit read as N s/m)
  D_c: [[5.0, 5.0], [5.0, 5.0]]                # published
  H_e: [[1.0, 0.0], [0.0, 1.0]]
  N: [50.0, 50.0]                  # published
  Lambda: [5.0, 5.0]               # published
  G: [[35.0, 0.0], [0.0, 35.0]]    # published
  delta: 3000.0                    # 1 kHz: sized to the period (N/s)
  switching: saturation            # 1 kHz: boundary layer instead of sgn
  phi: [1000.0, 1000.0]            # 1 kHz (N/s)
  bound: elementwise               # a true bound for mixed signs (ERRATA 3)
  absorption: squared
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
estimator:
  enabled: true                    # 1 kHz: adapts K_e_hat to the secant stiffness
  gamma: 400.0                     # normalised rate (1/s)
  normalised: true
  mu: 1.0e-8                       # real sensor: normalisation floor (m^2)
  structure: diagonal              # real sensor: the filtered regressors are per axis
  bound_update: true
  filter_bandwidth: 30.0           # real sensor: filtered regressors (rad/s)
  projection: true                 # real sensor: K_hat_e eigenvalues kept in [k_min, k_max]
  k_min: 10.0
  k_max: 1.0e6
  damping: true                    # real sensor: least-squares C_e_hat beside K_hat_e (observer, injection)
reference:
  kind: sine                       # tracking task: a moving desired force
  value: [10.0, 10.0]              # the mean (N)
  amplitude: [2.0, 2.0]            # N
  frequency_hz: 1.0
  ramp_time: 1.0                   # faded in from 0 over the first second
  start: 0.0
simulation:
  control_rate: 1000.0
  integration_step: 5.0e-4
  actuation_delay_periods: 1       # real arm: the effort of sample k acts from tick k+1 (a digital loop's period)
  duration: 10.0
claims:
  source: "tracking goals (issue 23): RMS error <= 1 % of the amplitude at 1 Hz"
  window_s: 5.0
  tracking_rms_pct: 1.0
  tracking_max_pct: 2.0
  effort_pp_Nm: 5.0
  effort_rate_max: 30.0
