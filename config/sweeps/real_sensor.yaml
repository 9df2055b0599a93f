# docs/robustness.md ("Realistic sensor"): example1_real_sensor.yaml's plant and reference
# against environments it was not designed for, at 1 kHz, with 0.05 N of white noise, 0.01 N quantisation, one sample of delay (the design's sensor).
name: real_sensor
base: ../scenarios/example1_real_sensor.yaml
duration: 10.0

controllers:
  sliding: {controller.type: sliding}                          # the real-sensor design
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
  # the baselines tuned over this set as the sliding design was (config/tune/pi_real_sensor.yaml,
  # admittance_real_sensor.yaml; docs/sweeps.md "Tuned baselines"), 2026-12-21
  pi_tuned: {controller.type: pi, pi.K_p: [1.719, 1.719], pi.K_i: [3.85, 3.85],
             pi.K_v: [61.5, 61.5]}
  admittance_tuned: {controller.type: admittance, admittance.mass: [6.035, 6.035],
                     admittance.damping: [192.2, 192.2], admittance.K_pd: [1436.0, 1436.0],
                     admittance.K_dd: [206.1, 206.1]}
grid:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
maps: {x: environment.stiffness, y: environment.damping}
