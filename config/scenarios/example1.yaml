# Example 1 (section 5.1) redesigned to meet the paper's accuracy with the law sampled at
# 1 kHz. Plant, environment and starting uncertainty (K_e_hat = 10 K_e, D_k = 3) are the
# published ones; every change is marked "1 kHz" and measured in docs/reproduction.md.
name: example1
description: Section 5.1's plant and uncertainty with a controller that works sampled at 1 kHz.
arm:
  lengths: [1.0, 1.0]              # published
  masses: [10.0, 10.0]             # published
  mass_model: point                # chosen
  gravity: [0.0, 0.0]              # chosen: horizontal plane
  initial_joint_positions: [0.0, 1.5707963267948966]   # chosen
sensor:
  stiffness: [1.0e4, 1.0e4]        # published K_so
  angle: 0.0                       # chosen (R = I)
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
  Lambda: [1.5, 1.5]               # published
  G: [[35.0, 0.0], [0.0, 35.0]]    # published
  delta: 300.0                     # 1 kHz: sized to the period (N/s)
  switching: saturation            # 1 kHz: boundary layer instead of sgn
  phi: [1000.0, 1000.0]            # 1 kHz: boundary-layer width (N/s)
  bound: elementwise               # eq. 16 (identical to the paper's for diagonal matrices)
  absorption: squared              # eq. 18 with ||w||^2 (ERRATA 2)
  epsilon: 1.0e-4                  # 1 kHz: regularises eq. 18 at w = 0
estimator:
  enabled: true
  gamma: 400.0                     # 1 kHz: normalised rate (1/s)
  normalised: true                 # 1 kHz: gradient / (mu + |x_e|^2)
  mu: 1.0e-6
  structure: diagonal
  start_time: 0.0
  bound_update: true
reference:
  kind: ramp                       # 1 kHz: smooth ramp
  ramp_time: 1.0
  value: [10.0, 10.0]              # chosen
  start: 0.0
simulation:
  control_rate: 1000.0
  integration_step: 5.0e-4
  duration: 10.0
claims:
  source: "accuracy goal at 1 kHz (issue 2)"
  steady_state_error_pct: 0.2
  settling_time_s: 2.5
  chattering_pct: 0.5
  stiffness_error_pct: 0.01
  tracking_rms_pct: 0.01           # F − F_d over the last second, % of F_d
  effort_pp_Nm: 3.0                # 2.6 N·m: the environment mode this design leaves undamped
  environment_velocity_pp: 0.005   # m/s (4.2 mm/s: the same mode; the real-sensor design damps it)
