# docs/robustness.md ("Realistic sensor"): example1_real_sensor.yaml's plant and reference
# against environments it was not designed for, at 1 kHz, with 0.5 N of noise with the same quantum and delay; the observer told so (force_noise 0.5 N, force_drift scaled by (0.5/0.05)^2).
name: real_sensor_noisy
base: ../scenarios/example1_real_sensor.yaml
duration: 10.0
fixed: {sensor.noise_std: 0.5, observer.force_noise: 0.5, observer.force_drift: 3.0e-3}
controllers:
  sliding: {controller.type: sliding}                          # the real-sensor design
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
maps: {x: environment.stiffness, y: environment.damping}
