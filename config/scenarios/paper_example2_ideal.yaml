# paper_example2.yaml with a near-ideal robust term, for `--control continuous` (issue 12).
# Two changes, marked "ideal:"; everything else is as published. tools/ideal_regularisation.py
# sweeps phi, delta and epsilon around this file (table in docs/continuous.md). Sampled, this
# law fails at every rate tried (docs/reproduction.md).
# Origin: section 4.2 of the paper (the second example), every value as published. Values the
# paper leaves out are marked "chosen" and justified in docs/paper_notes.md.
name: paper_example2_ideal
description: Coupled nonlinear stiffness with damping; sliding law without the estimator.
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
  delta: 1.0e-3                    # chosen
  switching: saturation            # ideal: eq. 15's sgn(s_i) -> sat(s_i/phi_i); sgn ends the run
  phi: [1.0e-3, 1.0e-3]            #   at 3 ms; ideal: 1e-4 and 1e-5 run on 1e-16 s steps
  bound: elementwise               # a true bound for mixed signs (ERRATA 3)
  absorption: paper                # ideal: eq. 18 as printed, ||w|| (bounded); ||w||^2 pulls w to 0
                                   #   in finite time (ERRATA 2)
  epsilon: 1.0e-9
estimator:
  enabled: false                   # published: not used for a nonlinear stiffness
reference:
  kind: step                       # chosen
  value: [10.0, 10.0]              # chosen
  start: 0.0
simulation:
  control_rate: 1000.0
  integration_step: 5.0e-4
  duration: 10.0
claims:
  source: "Section 4.2, Figs. 10-13"
  steady_state_error_pct: 0.2
  settling_time_s: 2.0
