# paper_example1.yaml with a near-ideal robust term, for `--control continuous` (issue 12).
# Two changes, marked "ideal:"; everything else is as published. tools/ideal_regularisation.py
# sweeps phi, delta and epsilon around this file (table in docs/continuous.md). Sampled, this
# law fails at every rate tried (docs/reproduction.md).
# Origin: section 5.1 of the paper, every value as published. Values the paper leaves out are
# marked "chosen" and justified in docs/paper_notes.md.
name: paper_example1_ideal
description: Constant, diagonal stiffness, no damping; sliding law with the adaptive estimator.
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
  delta: 1.0e-3                    # chosen: "a very small positive number"
  switching: saturation            # ideal: eq. 15's sgn(s_i) -> sat(s_i/phi_i); sgn ends the run
  phi: [1.0e-3, 1.0e-3]            #   at 13 ms; ideal: 1e-4 runs on 1e-16 s steps, 1e-5 splits x/y
  bound: elementwise               # eq. 16 (identical to the paper's for diagonal matrices)
  absorption: paper                # ideal: eq. 18 as printed, ||w|| (bounded); ||w||^2 pulls w to 0
                                   #   in finite time (ERRATA 2)
  epsilon: 1.0e-9                  # chosen: only guards 0/0
estimator:
  enabled: true
  gamma: 100.0                     # published
  normalised: false
  structure: diagonal
  start_time: 0.0
  bound_update: true
reference:
  kind: step                       # chosen
  value: [10.0, 10.0]              # chosen
  start: 0.0
simulation:
  control_rate: 1000.0
  integration_step: 5.0e-4
  duration: 10.0
claims:
  source: "Section 5.1, Figs. 3-8"
  steady_state_error_pct: 0.2
  settling_time_s: 2.0
  stiffness_error_pct: 0.01
  D_k_final: [0.25, 1.1]
