# Example 2 (section 4.2) redesigned to meet the paper's accuracy with the law sampled at
# 1 kHz. Plant, environment and starting estimates are the published ones; every change
# is marked "1 kHz" and measured in docs/reproduction.md.
name: example2
description: Section 4.2's plant and estimates with a controller that works sampled at 1 kHz.
arm:
  lengths: [1.0, 1.0]
  masses: [10.0, 10.0]
  mass_model: point                # chosen
  gravity: [0.0, 0.0]              # chosen
  initial_joint_positions: [0.0, 1.5707963267948966]   # chosen
sensor:
  stiffness: [1.0e4, 1.0e4]
  angle: 0.0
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
estimator:
  enabled: true                    # 1 kHz: adapts K_e_hat to the secant stiffness
  gamma: 400.0                     # normalised rate (1/s)
  normalised: true
  mu: 1.0e-6
  structure: symmetric             # K_e is coupled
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
  tracking_rms_pct: 0.001          # F − F_d over the last second, % of F_d
  effort_pp_Nm: 0.01               # N·m (0.0015)
  environment_velocity_pp: 1.0e-5  # m/s (7e-6)
